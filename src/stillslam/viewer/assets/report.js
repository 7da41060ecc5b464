// report.html's script: the run's map, keyframes, trajectory and ground truth drawn by the
// viewer's MapScene (map_scene.js) from the scene embedded in the page (a file:// page can fetch
// nothing), and the thumbnail strip's larger view. It records what it drew in <body>'s data
// attributes (page_probe.js) for the headless browser test.
'use strict';

(() => {
  const probe = window.StillslamProbe;
  const $ = (id) => document.getElementById(id);

  function drawScene() {
    const data = $('report-scene');
    if (!data || !window.THREE) return;
    const scene = JSON.parse(data.textContent);
    const view = new window.StillslamMapScene($('map-view'));
    if (scene.ground_truth.length > 0) view.setGroundTruth(scene.ground_truth);
    view.setMap(scene.map);
    probe.set('drawnLandmarks', view.drawnLandmarks);
    probe.set('drawnKeyframes', view.drawnKeyframes);
    $('show-covisibility').addEventListener('change', (e) => view.setVisible('covisibility', e.target.checked));
    $('show-ground-truth').addEventListener('change', (e) => view.setVisible('truth', e.target.checked));
  }

  // A click on a thumbnail shows its picture at full size over the page; a click or Escape
  // closes it. Without scripts the link opens the picture itself.
  function wireThumbnails() {
    const lightbox = $('lightbox');
    if (!lightbox) return;
    const close = () => lightbox.classList.add('hidden');
    lightbox.addEventListener('click', close);
    document.addEventListener('keydown', (e) => { if (e.key === 'Escape') close(); });
    for (const link of document.querySelectorAll('.thumbnails a')) {
      link.addEventListener('click', (e) => {
        e.preventDefault();
        $('lightbox-image').src = link.getAttribute('href');
        $('lightbox-caption').textContent = link.dataset.caption;
        lightbox.classList.remove('hidden');
        probe.bump('lightboxOpens');
      });
      const image = link.querySelector('img');
      const loaded = () => probe.bump('thumbnailLoads');
      if (image.complete && image.naturalWidth > 0) loaded();
      else image.addEventListener('load', loaded);
    }
  }

  wireThumbnails();
  drawScene();
})();
