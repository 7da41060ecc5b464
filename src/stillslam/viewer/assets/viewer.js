// The viewer page: a live run (server-sent events from `stillslam run --viewer`) or a finished
// one (`stillslam view`, scrubbed with the slider). It writes what it drew into <body>'s data
// attributes (frame updates, drawn landmarks and keyframes; page_probe.js counts errors) so a
// headless browser test can compare them with the server's figures.
'use strict';

const body = document.body;
const $ = (id) => document.getElementById(id);
const { bump } = window.StillslamProbe;  // page_probe.js: counters and script errors

const STAGE_COLOURS = {
  load: '#6c7a89', registration: '#8fbcbb', enhance: '#88c0d0', features: '#5fb3f3',
  detection: '#ebcb8b', dynamics: '#d08770', lines: '#b48ead', tracking: '#a3be8c',
  mapping: '#e05fd3',
};
// Stages not stacked: the total is the sum, and the detector's time overlaps detection's wait.
const UNSTACKED = new Set(['track_total', 'detector']);

class TimingStrip {
  constructor(canvas, legend, capacity) {
    this.canvas = canvas;
    this.legend = legend;
    this.capacity = capacity;
    this.frames = [];
    this.stages = new Set();
  }

  push(timings) {
    this.frames.push(timings || {});
    if (this.frames.length > this.capacity) this.frames.shift();
    for (const stage of Object.keys(timings || {})) {
      if (!UNSTACKED.has(stage) && !this.stages.has(stage)) {
        this.stages.add(stage);
        this.drawLegend();
      }
    }
  }

  set(frames) {
    this.frames = frames.slice(-this.capacity);
    for (const f of this.frames) for (const s of Object.keys(f)) if (!UNSTACKED.has(s)) this.stages.add(s);
    this.drawLegend();
  }

  drawLegend() {
    this.legend.textContent = '';
    for (const stage of this.stages) {
      const item = document.createElement('span');
      const swatch = document.createElement('i');
      swatch.style.background = STAGE_COLOURS[stage] || '#999';
      item.append(swatch, stage);
      this.legend.append(item);
    }
  }

  draw(highlight) {
    const c = this.canvas;
    const width = c.clientWidth || c.width;
    if (c.width !== width) c.width = width;
    const g = c.getContext('2d');
    g.clearRect(0, 0, c.width, c.height);
    let top = 10;
    for (const f of this.frames) {
      let sum = 0;
      for (const s of this.stages) sum += f[s] || 0;
      top = Math.max(top, sum);
    }
    const scale = (c.height - 14) / top;
    const bar = c.width / this.capacity;
    this.frames.forEach((f, i) => {
      let y = c.height;
      for (const s of this.stages) {
        const h = (f[s] || 0) * scale;
        g.fillStyle = STAGE_COLOURS[s] || '#999';
        g.fillRect(i * bar, y - h, Math.max(1, bar - 0.5), h);
        y -= h;
      }
      if (i === highlight) {
        g.strokeStyle = '#fff';
        g.strokeRect(i * bar, 0, Math.max(1, bar), c.height);
      }
    });
    g.fillStyle = '#8892a2';
    g.font = '11px system-ui, sans-serif';
    g.fillText(`${top.toFixed(0)} ms`, 4, 11);
  }
}

const scene = new window.StillslamMapScene($('map-view'));
const strip = new TimingStrip($('timings'), $('timing-legend'), 200);
// The strip is redrawn at most as often as the 3-D view (map_scene.js), not on every event.
const stripPainter = new window.StillslamThrottle(() => strip.draw(), 20);
let imageBusy = false;
// The frame's JPEG is fetched and decoded only while its view is on screen and the tab shown.
let frameInView = true;
new IntersectionObserver((entries) => {
  frameInView = entries[entries.length - 1].isIntersecting;
}).observe($('frame-image').parentElement);
const frameShown = () => frameInView && document.visibilityState === 'visible';

function showFrame(frame, withImage) {
  $('frame-index').textContent = frame.index;
  const state = $('state');
  state.textContent = frame.state;
  state.className = 'badge ' + (frame.state === 'ok' ? 'ok' : frame.state === 'lost' ? 'lost' : '');
  const dynamics = frame.dynamics || {};
  $('dynamic').classList.toggle('hidden', !dynamics.dynamic_frame);
  $('rejected-count').textContent = dynamics.rejected_keypoints ?? '–';
  $('kept-count').textContent = frame.features ?? '–';
  if (frame.fps !== undefined) $('fps').textContent = frame.fps.toFixed(1);
  scene.setCurrentPose(frame.pose);
  $('frame-placeholder').classList.toggle('hidden', !!frame.image);
  $('frame-image').classList.toggle('hidden', !frame.image);
  if (withImage && frame.image && !imageBusy && frameShown()) {
    imageBusy = true;
    $('frame-image').src = `api/frame.jpg?index=${frame.index}`;
  }
  bump('frameUpdates');
}

$('frame-image').addEventListener('load', () => { imageBusy = false; bump('imageLoads'); });
$('frame-image').addEventListener('error', () => { imageBusy = false; });

function showMap(map) {
  scene.setMap(map);
  $('landmark-count').textContent = map.landmarks.length;
  $('keyframe-count').textContent = map.keyframes.length;
  $('loop-count').textContent = (map.counters && map.counters.loops_closed) || 0;
  body.dataset.drawnLandmarks = String(scene.drawnLandmarks);
  body.dataset.drawnKeyframes = String(scene.drawnKeyframes);
  bump('mapUpdates');
}

async function getJson(path) {
  const response = await fetch(path, { cache: 'no-store' });
  if (!response.ok) throw new Error(`${path}: ${response.status}`);
  return response.json();
}

async function loadMap() {
  showMap(await getJson('api/map'));
}

function live() {
  let mapLoading = false;
  let mapAgain = false;
  const refreshMap = async () => {
    if (mapLoading) { mapAgain = true; return; }
    mapLoading = true;
    try { await loadMap(); } finally { mapLoading = false; }
    if (mapAgain) { mapAgain = false; refreshMap(); }
  };
  const events = new EventSource('api/events');
  events.addEventListener('frame', (e) => {
    const frame = JSON.parse(e.data);
    for (const timings of frame.skipped_timings_ms || []) strip.push(timings);
    strip.push(frame.timings_ms);
    stripPainter.request();
    showFrame(frame, true);
  });
  events.addEventListener('map', () => refreshMap());
  events.addEventListener('finished', () => {
    events.close();
    $('state').textContent = 'run finished';
    body.dataset.finished = 'true';
    refreshMap();
  });
  refreshMap();
}

async function recorded(info) {
  const frames = await getJson('api/frames');
  await loadMap();
  const slider = $('frame-slider');
  $('scrubber').classList.remove('hidden');
  slider.max = String(Math.max(0, frames.length - 1));
  const timings = frames.map((f) => f.timings_ms);
  const span = strip.capacity;
  const show = async (i) => {
    const frame = await getJson(`api/frame?index=${i}`);
    const start = Math.max(0, Math.min(i - span / 2, frames.length - span));
    strip.set(timings.slice(start, start + span));
    strip.draw(i - start);
    showFrame(frame, info.images);
  };
  slider.addEventListener('input', () => show(Number(slider.value)));
  let timer = null;
  const play = () => {
    if (timer) { clearInterval(timer); timer = null; $('play').textContent = 'play'; return; }
    $('play').textContent = 'pause';
    timer = setInterval(() => {
      const next = Number(slider.value) + 1;
      if (next >= frames.length) { play(); return; }
      slider.value = String(next);
      show(next);
    }, 60);
  };
  $('play').addEventListener('click', play);
  await show(0);
  if (new URLSearchParams(location.search).has('play')) play();
}

async function start() {
  const info = await getJson('api/info');
  body.dataset.mode = info.mode;
  $('title').textContent = info.title;
  document.title = `stillslam · ${info.title}`;
  $('show-covisibility').addEventListener('change', (e) => scene.setVisible('covisibility', e.target.checked));
  $('show-ground-truth').addEventListener('change', (e) => scene.setVisible('truth', e.target.checked));
  $('follow-camera').addEventListener('change', (e) => { scene.follow = e.target.checked; });
  const truth = await getJson('api/groundtruth');
  if (truth.length > 0) scene.setGroundTruth(truth);
  if (info.mode === 'live') live(); else await recorded(info);
}

start().catch((error) => console.error(error));
