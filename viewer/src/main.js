// clamber's motion player: loads the motion.glb inlined in the page (base64), plays its
// animation over the environment, with play/pause, a timeline (frame and mode), speed, an
// orbit camera and a switch for the grasp markers. The goal and the centre-of-mass path are
// nodes of the .glb itself (docs/viewer.md).
//
// Test hook: a URL fragment "#frame=N" opens the page paused at frame N; when the first
// picture of that frame is drawn the page logs "clamber-viewer: ready frame=N load_ms=T".
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const started = performance.now();
window.addEventListener('error', (event) => console.error('clamber-viewer: ' + event.message));

function decodeBase64(text) {
  const binary = atob(text.trim());
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes.buffer;
}

function requestedFrame() {
  const match = /(?:^#|&)frame=(\d+)/.exec(window.location.hash);
  return match ? Number(match[1]) : null;
}

function makeRenderer(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(container.clientWidth, container.clientHeight);
  container.appendChild(renderer.domElement);
  return renderer;
}

// The camera starts fitted to the scene. A 2D scene is seen from the front (+Z, its plane's
// normal), slightly from above, as close as lets its width and height fit. A 3D scene is seen
// from above a front corner (its floor plan and walls both readable), far enough that the
// scene's bounding sphere fits the view.
function frameCamera(camera, controls, box, space) {
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3());
  const halfHeight = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  let direction, distance;
  if (space === '3d') {
    const radius = Math.max(size.length() / 2, 1);
    direction = new THREE.Vector3(0.55, 0.9, 1);
    distance = 0.7 * radius / Math.sin(Math.atan(halfHeight * Math.min(camera.aspect, 1)));
  } else {
    const fit = Math.max(size.x / (2 * halfHeight * camera.aspect), size.y / (2 * halfHeight), 1);
    direction = new THREE.Vector3(0.08, 0.22, 1);
    distance = 1.25 * fit + size.z / 2;
  }
  camera.position.copy(centre).add(direction.normalize().multiplyScalar(distance));
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

const kCutawayMargin = 0.25;  // m above the highest joint (the head's top is ~0.1 m above it)

function extras3d(gltf) {
  return ((gltf.parser.json.animations[0] || {}).extras || {}).space === '3d';
}

function start(gltf) {
  const container = document.getElementById('view');
  const renderer = makeRenderer(container);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2228);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404850, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, 8, 6);
  scene.add(sun);
  scene.add(gltf.scene);


  // The body moves far from its bind pose: its bind-pose bounds would cull it.
  gltf.scene.traverse((object) => { if (object.isSkinnedMesh) object.frustumCulled = false; });
  const grasps = gltf.scene.getObjectByName('grasps');
  // A 2D scene's mesh is a slab in front of its plane (z = 0): see through it, or the grasp
  // markers on walls and under bars would hide inside it.
  const environment = gltf.scene.getObjectByName('environment');
  if (environment) {
    environment.traverse((object) => {
      if (!object.material) return;
      object.material.transparent = true;
      object.material.opacity = 0.6;
      object.material.depthWrite = false;
    });
  }

  // A 3D scene's floors and roofs hide the character seen from above: everything higher than
  // a little over the character's highest joint is cut away (three.js local clipping), and the
  // cut follows the character as it climbs. The body itself is never cut.
  let bones = [];
  gltf.scene.traverse((object) => { if (object.isSkinnedMesh && bones.length === 0) bones = object.skeleton.bones; });
  const cutaway = extras3d(gltf) ? new THREE.Plane(new THREE.Vector3(0, -1, 0), Infinity) : null;
  if (cutaway) {
    renderer.localClippingEnabled = true;
    for (const name of ['environment', 'grasps']) {
      gltf.scene.getObjectByName(name)?.traverse((object) => { if (object.material) object.material.clippingPlanes = [cutaway]; });
    }
  }
  const scratch = new THREE.Vector3();
  function moveCutaway() {
    if (!cutaway || bones.length === 0) return;
    gltf.scene.updateMatrixWorld(true);
    let top = -Infinity;
    for (const bone of bones) top = Math.max(top, bone.getWorldPosition(scratch).y);
    cutaway.constant = top + kCutawayMargin;
  }

  const clip = gltf.animations[0];
  const extras = (gltf.parser.json.animations[0] || {}).extras || {};
  const fps = extras.fps || 30;
  const modes = extras.modes || [];
  const frameCount = extras.frame_count || Math.round(clip.duration * fps) + 1;
  const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.01, 1000);
  const controls = new OrbitControls(camera, renderer.domElement);
  frameCamera(camera, controls, new THREE.Box3().setFromObject(gltf.scene), extras.space);
  const mixer = new THREE.AnimationMixer(gltf.scene);
  // Played once and clamped: a repeating action would show frame 0 at the clip's last key.
  const action = mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();

  const ui = {
    play: document.getElementById('play'), timeline: document.getElementById('timeline'),
    frame: document.getElementById('frame'), speed: document.getElementById('speed'),
    showGrasps: document.getElementById('showGrasps'),
  };
  ui.timeline.max = String(frameCount - 1);

  const fixedFrame = requestedFrame();
  let playing = fixedFrame === null;
  let time = fixedFrame === null ? 0 : Math.min(fixedFrame, frameCount - 1) / fps;
  const duration = (frameCount - 1) / fps;

  function show() {
    const frame = Math.min(frameCount - 1, Math.round(time * fps));
    action.time = Math.min(time, duration);  // exact pose at that time (see poseAt in tests/gltf_check.mjs)
    mixer.update(0);
    moveCutaway();
    ui.timeline.value = String(frame);
    ui.frame.textContent = `frame ${frame} / ${frameCount - 1} · ${modes[frame] || ''}`;
    renderer.render(scene, camera);
    return frame;
  }
  ui.play.textContent = playing ? 'pause' : 'play';
  ui.play.addEventListener('click', () => { playing = !playing; ui.play.textContent = playing ? 'pause' : 'play'; });
  ui.timeline.addEventListener('input', () => { time = Number(ui.timeline.value) / fps; show(); });
  ui.showGrasps.addEventListener('change', () => { if (grasps) grasps.visible = ui.showGrasps.checked; });
  window.addEventListener('resize', () => {
    camera.aspect = container.clientWidth / container.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(container.clientWidth, container.clientHeight);
  });
  controls.addEventListener('change', () => { if (!playing) show(); });

  let last = performance.now();
  function tick(now) {
    if (playing) {
      time += ((now - last) / 1000) * Number(ui.speed.value);
      if (time > duration) time = 0;
    }
    last = now;
    show();
    requestAnimationFrame(tick);
  }
  const frame = show();
  console.log(`clamber-viewer: ready frame=${frame} frames=${frameCount} load_ms=${(performance.now() - started).toFixed(0)}`);
  window.clamberViewer = { frameCount, fps, setFrame: (f) => { time = f / fps; return show(); } };
  requestAnimationFrame(tick);
}

const data = document.getElementById('clamber-motion').textContent;
if (data.trim().startsWith('__')) {
  document.getElementById('message').textContent = 'This is the viewer template: clamber plan fills in a motion.';
} else {
  new GLTFLoader().parse(decodeBase64(data), '', start, (error) => {
    document.getElementById('message').textContent = 'Could not read the motion: ' + error;
    console.error('clamber-viewer: ' + error);
  });
}
