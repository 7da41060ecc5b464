// The 3-D map: landmarks, keyframe frusta, covisibility edges, the current camera, the estimated
// trajectory and the ground truth, drawn with three.js (Debian's libjs-three, r111, which ships
// no OrbitControls: OrbitControl below is our own). Shared by the live/offline viewer and
// report.html. Poses are [tx, ty, tz, qx, qy, qz, qw], camera-to-world; the world is the first
// camera's frame (x right, y down, z forward), shown turned so that "up" is up on screen.
'use strict';

class OrbitControl {
  constructor(camera, element, onChange) {
    this.camera = camera;
    this.onChange = onChange;
    this.target = new THREE.Vector3();
    this.distance = 4;
    this.azimuth = -0.6;   // radians around the vertical axis
    this.elevation = 0.5;  // radians above the horizon
    this.drag = null;
    element.addEventListener('contextmenu', (e) => e.preventDefault());
    element.addEventListener('pointerdown', (e) => {
      this.drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
      element.setPointerCapture(e.pointerId);
    });
    element.addEventListener('pointerup', () => { this.drag = null; });
    element.addEventListener('pointermove', (e) => {
      if (!this.drag) return;
      const dx = e.clientX - this.drag.x;
      const dy = e.clientY - this.drag.y;
      this.drag.x = e.clientX;
      this.drag.y = e.clientY;
      if (this.drag.pan) this.pan(dx, dy); else this.rotate(dx, dy);
    });
    element.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.distance = Math.min(500, Math.max(0.05, this.distance * Math.exp(e.deltaY * 0.001)));
      this.update();
    }, { passive: false });
    this.update();
  }

  rotate(dx, dy) {
    this.azimuth -= dx * 0.006;
    this.elevation = Math.min(1.55, Math.max(-1.55, this.elevation + dy * 0.006));
    this.update();
  }

  pan(dx, dy) {
    // Move the target in the camera's screen plane, scaled so the map follows the pointer.
    const scale = this.distance * 0.0016;
    const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 1);
    this.target.addScaledVector(right, -dx * scale).addScaledVector(up, dy * scale);
    this.update();
  }

  frame(box) {
    // Looks at a bounding box from far enough to see it whole.
    if (box.isEmpty()) return;
    box.getCenter(this.target);
    const size = box.getSize(new THREE.Vector3()).length();
    this.distance = Math.max(0.5, size * 1.1);
    this.update();
  }

  update() {
    const c = Math.cos(this.elevation);
    const offset = new THREE.Vector3(c * Math.sin(this.azimuth), Math.sin(this.elevation),
                                     c * Math.cos(this.azimuth)).multiplyScalar(this.distance);
    this.camera.position.copy(this.target).add(offset);
    this.camera.lookAt(this.target);
    this.camera.updateMatrixWorld();
    if (this.onChange) this.onChange();
  }
}

function poseMatrix(pose) {
  const m = new THREE.Matrix4();
  m.compose(new THREE.Vector3(pose[0], pose[1], pose[2]),
            new THREE.Quaternion(pose[3], pose[4], pose[5], pose[6]), new THREE.Vector3(1, 1, 1));
  return m;
}

// The 8 line segments of a camera frustum (apex and image-plane corners), camera frame.
function frustumSegments(size) {
  const w = size, h = size * 0.75, z = size * 0.8;
  const corners = [[-w, -h, z], [w, -h, z], [w, h, z], [-w, h, z]];
  const segments = [];
  for (let i = 0; i < 4; ++i) {
    segments.push([0, 0, 0], corners[i], corners[i], corners[(i + 1) % 4]);
  }
  return segments.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
}

// Runs `draw` at most `hz` times a second however often it is asked for, the last ask always
// served (a timer, then an animation frame: a hidden tab draws nothing). The page redraws only
// when something changed (a snapshot arrived, the user moved the view), never in a loop.
class Throttle {
  constructor(draw, hz) {
    this.draw = draw;
    this.interval = 1000 / hz;
    this.last = -Infinity;
    this.timer = null;
  }

  request() {
    if (this.timer !== null) return;
    const wait = Math.max(0, this.last + this.interval - performance.now());
    // Drawn in an animation frame, where the browser presents a canvas drawn (a WebGL canvas
    // drawn from a plain timer came out black in headless Chromium's screenshots).
    this.timer = setTimeout(() => requestAnimationFrame(() => {
      this.timer = null;
      this.last = performance.now();
      this.draw();
    }), wait);
  }
}

// Redraws of the 3-D view per second, at most: enough to follow a camera moving at walking
// pace and to orbit smoothly, a third of what redrawing on every 30 Hz frame cost.
const MAX_RENDER_HZ = 20;

// One layer's vertex positions in a preallocated Float32Array that grows by doubling: a map
// snapshot writes into it and re-uploads the same GL buffer instead of making a new geometry,
// material and buffer each time. Layers are never culled, as their bounds change in place.
class PositionBuffer {
  constructor(object) {
    this.object = object;
    object.frustumCulled = false;
    this.allocate(3 * 1024);
  }

  allocate(floats) {
    if (this.object.geometry) this.object.geometry.dispose();
    this.array = new Float32Array(floats);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position',
                          new THREE.BufferAttribute(this.array, 3).setUsage(THREE.DynamicDrawUsage));
    geometry.setDrawRange(0, 0);
    this.object.geometry = geometry;
  }

  // Puts `count` vertices, written by fill(array) as x, y, z, ..., in place of the old ones.
  write(count, fill) {
    if (3 * count > this.array.length) {
      let floats = this.array.length;
      while (floats < 3 * count) floats *= 2;
      this.allocate(floats);
    }
    fill(this.array);
    const position = this.object.geometry.getAttribute('position');
    position.updateRange = { offset: 0, count: 3 * count };
    position.needsUpdate = true;
    this.object.geometry.setDrawRange(0, count);
  }

  set(flat) {
    this.write(flat.length / 3, (array) => array.set(flat));
  }
}

class MapScene {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0x0d1014);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(55, 1, 0.01, 1000);
    this.world = new THREE.Group();
    this.world.rotation.x = Math.PI;  // camera frame y down, z forward -> screen y up
    this.scene.add(this.world);
    const grid = new THREE.GridHelper(10, 20, 0x2a3340, 0x1c232c);
    grid.position.y = -1.2;
    this.scene.add(grid);
    this.layers = {};
    this.buffers = {};
    this.addLayer('landmarks', new THREE.Points(undefined, new THREE.PointsMaterial(
        { color: 0xc8ccd4, size: 2, sizeAttenuation: false })));
    this.addLayer('keyframes', new THREE.LineSegments(undefined,
        new THREE.LineBasicMaterial({ color: 0x5fb3f3 })));
    this.addLayer('covisibility', new THREE.LineSegments(undefined, new THREE.LineBasicMaterial(
        { color: 0x7a5cff, transparent: true, opacity: 0.35 })));
    this.layers.covisibility.visible = false;
    this.addLayer('trajectory', new THREE.Line(undefined,
        new THREE.LineBasicMaterial({ color: 0xe05fd3 })));
    this.addLayer('truth', new THREE.Line(undefined,
        new THREE.LineBasicMaterial({ color: 0x56d364 })));
    this.painter = new Throttle(() => this.renderer.render(this.scene, this.camera),
                                MAX_RENDER_HZ);
    this.drawnLandmarks = 0;
    this.drawnKeyframes = 0;
    this.follow = false;
    this.framed = false;
    this.frustumTemplate = frustumSegments(0.06);
    this.control = new OrbitControl(this.camera, this.renderer.domElement, () => this.render());
    this.currentCamera = this.makeCurrentCamera();
    window.addEventListener('resize', () => this.resize());
    this.resize();
  }

  addLayer(name, object) {
    this.layers[name] = object;
    this.buffers[name] = new PositionBuffer(object);
    this.world.add(object);
  }

  makeCurrentCamera() {
    const flat = [];
    for (const p of frustumSegments(0.12)) flat.push(p.x, p.y, p.z);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(flat, 3));
    const camera = new THREE.LineSegments(geometry,
                                          new THREE.LineBasicMaterial({ color: 0xff9f1c }));
    camera.matrixAutoUpdate = false;
    camera.visible = false;
    this.world.add(camera);
    return camera;
  }

  resize() {
    const width = Math.max(1, this.container.clientWidth);
    const height = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  setMap(map) {
    const landmarks = map.landmarks;
    this.buffers.landmarks.write(landmarks.length, (array) => {
      landmarks.forEach((p, i) => { array[3 * i] = p[0]; array[3 * i + 1] = p[1]; array[3 * i + 2] = p[2]; });
    });
    this.drawnLandmarks = landmarks.length;

    const template = this.frustumTemplate;
    const centres = {};
    const m = new THREE.Matrix4();
    const q = new THREE.Vector3();
    this.buffers.keyframes.write(map.keyframes.length * template.length, (array) => {
      let i = 0;
      for (const keyframe of map.keyframes) {
        m.copy(poseMatrix(keyframe.pose));
        for (const p of template) {
          q.copy(p).applyMatrix4(m);
          array[i++] = q.x;
          array[i++] = q.y;
          array[i++] = q.z;
        }
        centres[keyframe.id] = keyframe.pose;
      }
    });
    this.drawnKeyframes = map.keyframes.length;

    const edges = [];
    for (const [a, b] of map.covisibility) {
      if (!centres[a] || !centres[b]) continue;
      edges.push(centres[a][0], centres[a][1], centres[a][2], centres[b][0], centres[b][1], centres[b][2]);
    }
    this.buffers.covisibility.set(edges);

    const trajectory = map.trajectory || [];
    this.buffers.trajectory.set(trajectory);
    if (!this.framed && this.drawnLandmarks > 0) {
      this.framed = true;
      this.control.frame(this.viewBox(this.buffers.landmarks.array.subarray(0, 3 * landmarks.length),
                                      trajectory));
    }
    this.render();
  }

  // What the first view looks at: the trajectory and the central 90 % of the landmarks along
  // each axis (a few far-off landmarks would otherwise shrink the map to a dot).
  viewBox(points, trajectory) {
    this.world.updateMatrixWorld();
    const toScreen = this.world.matrixWorld;
    const v = new THREE.Vector3();
    const axes = [[], [], []];
    for (let i = 0; i + 2 < points.length; i += 3) {
      v.set(points[i], points[i + 1], points[i + 2]).applyMatrix4(toScreen);
      axes[0].push(v.x);
      axes[1].push(v.y);
      axes[2].push(v.z);
    }
    const box = new THREE.Box3();
    if (axes[0].length > 0) {
      const low = [];
      const high = [];
      for (const values of axes) {
        values.sort((a, b) => a - b);
        low.push(values[Math.floor(0.05 * (values.length - 1))]);
        high.push(values[Math.ceil(0.95 * (values.length - 1))]);
      }
      box.set(new THREE.Vector3(...low), new THREE.Vector3(...high));
    }
    for (let i = 0; i + 2 < trajectory.length; i += 3) {
      box.expandByPoint(v.set(trajectory[i], trajectory[i + 1], trajectory[i + 2]).applyMatrix4(toScreen));
    }
    return box;
  }

  setGroundTruth(flat) {
    this.buffers.truth.set(flat);
    this.render();
  }

  setVisible(name, visible) {
    this.layers[name].visible = visible;
    this.render();
  }

  setCurrentPose(pose) {
    if (!pose) {
      this.currentCamera.visible = false;
    } else {
      this.currentCamera.matrix.copy(poseMatrix(pose));
      this.currentCamera.matrixWorldNeedsUpdate = true;
      this.currentCamera.visible = true;
      if (this.follow) {
        const centre = new THREE.Vector3(pose[0], pose[1], pose[2]);
        this.world.updateMatrixWorld();
        this.control.target.copy(centre.applyMatrix4(this.world.matrixWorld));
        this.control.update();
        return;
      }
    }
    this.render();
  }

  // Asks for a redraw (served within 1 / MAX_RENDER_HZ s; many asks, one redraw).
  render() {
    this.painter.request();
  }
}

window.StillslamMapScene = MapScene;
window.StillslamThrottle = Throttle;
