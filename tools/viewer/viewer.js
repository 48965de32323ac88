// The crowd viewer's code (index.html): loads the .glb, plays its animation "crowd" at the
// file's key times, with orbit controls and a frame slider. Status and errors go to #status and
// to the page title, where the headless-Chromium test reads them (tests/cli/check_viewer.sh);
// so does the pose shown: the body's data-frame (the frame on the slider) and data-root (the
// first walker's root joint there, world space, "x y z" in metres). ?frame=N (or last) starts
// paused at that frame, as the slider set there.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const status = document.getElementById('status');
const slider = document.getElementById('frame');
const frameText = document.getElementById('frame-text');
const playButton = document.getElementById('play');

function report(text, isError = false) {
  status.textContent = text;
  document.title = `crowdik viewer ${isError ? 'error' : 'ok'}: ${text}`;
}
window.addEventListener('error', (e) => report(String(e.message), true));
window.addEventListener('unhandledrejection', (e) => report(String(e.reason), true));

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20242a);
// A dim sky and a low sun: under a bright even light every slope of the terrain shades alike
// and its relief does not read.
scene.add(new THREE.HemisphereLight(0xdde4ff, 0x303028, 1.0));
const sun = new THREE.DirectionalLight(0xfff4e0, 3.0);
sun.position.set(4, 3, 2);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.05, 500);
camera.position.set(-2, 3, 6);
const controls = new OrbitControls(camera, renderer.domElement);
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

let mixer = null, action = null, clip = null, fps = 60, frames = 1, time = 0, playing = true;
let humanoids = 0, shownFrames = 0, walkerRoot = null;
const clock = new THREE.Clock();

function showFrame(f) {
  slider.value = String(f);
  frameText.textContent = `frame ${f} of ${frames - 1}`;
}

// Poses the crowd at time t of the clip. The action plays once and is clamped (LoopOnce,
// clampWhenFinished): under three.js's default LoopRepeat setTime(duration) wraps to 0 and the
// slider's last position shows frame 0. Clamping shows the last key itself, where setting a time
// an epsilon short of the end would blend in the one before it. A clamped action pauses itself
// at its end, and a paused action ignores setTime: it is unpaused first.
function poseAt(t) {
  action.paused = false;
  mixer.setTime(t);
}

// Looks at the crowd: the box of every joint over the whole animation (at most 32 frames of it,
// the first and the last among them), since a crowd walks out of its frame-0 box.
function frameCamera(root) {
  const bones = [];
  root.traverse((o) => { if (o.isBone) bones.push(o); });
  const box = new THREE.Box3();
  const p = new THREE.Vector3();
  const samples = Math.min(frames, 32);
  for (let k = 0; k < samples; ++k) {
    poseAt(samples > 1 ? (k / (samples - 1)) * clip.duration : 0);
    root.updateMatrixWorld(true);
    for (const b of bones) box.expandByPoint(b.getWorldPosition(p));
  }
  const center = box.getCenter(new THREE.Vector3());
  const size = Math.max(box.getSize(new THREE.Vector3()).length(), 2);
  controls.target.copy(center);
  camera.position.copy(center).add(new THREE.Vector3(-0.35, 0.45, 0.8).multiplyScalar(size));
  controls.update();
}

async function show(gltf) {
  clip = gltf.animations.find((a) => a.name === 'crowd') || gltf.animations[0];
  if (!clip) throw new Error('the file has no animation');
  // The frames: the keys of the longest track (a track that does not move may hold fewer).
  const times = clip.tracks.reduce((a, t) => (t.times.length > a.length ? t.times : a), []);
  frames = times.length;
  fps = frames > 1 ? (frames - 1) / (times[frames - 1] - times[0]) : 60;
  const skins = gltf.parser.json.skins || [];
  humanoids = skins.length;
  if (skins.length > 0) walkerRoot = await gltf.parser.getDependency('node', skins[0].joints[0]);
  gltf.scene.traverse((o) => { if (o.isMesh && o.name === 'terrain') lightTerrain(o); });
  scene.add(gltf.scene);
  mixer = new THREE.AnimationMixer(gltf.scene);
  action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  slider.max = String(frames - 1);
  frameCamera(gltf.scene);
  time = 0;
  const start = new URLSearchParams(location.search).get('frame');
  if (start !== null) {
    slider.value = start === 'last' ? slider.max : start;
    slider.dispatchEvent(new Event('input'));
  }
  report(`loaded: ${humanoids} humanoids, ${frames} frames at ${fps.toFixed(0)} fps`);
}

// The terrain shaded by the sun: normals from its own triangles, a matte surface.
function lightTerrain(mesh) {
  mesh.geometry.computeVertexNormals();
  mesh.material = new THREE.MeshLambertMaterial({ color: 0x9a9a86 });
}

function load(buffer) {
  const failed = (e) => report(`cannot read the file: ${e.message || e}`, true);
  new GLTFLoader().parse(buffer, '', (gltf) => show(gltf).catch(failed), failed);
}

slider.addEventListener('input', () => {
  playing = false;
  playButton.textContent = 'play';
  time = Number(slider.value) / fps;
});
playButton.addEventListener('click', () => {
  playing = !playing;
  playButton.textContent = playing ? 'pause' : 'play';
});
document.getElementById('file').addEventListener('change', (e) => {
  const file = e.target.files[0];
  if (file) file.arrayBuffer().then(load);
});

// The .glb beside the page: ?glb=..., else the one crowdik wrote the page for (data-glb), else
// crowd.glb. XMLHttpRequest rather than fetch: a page opened
// from disk may read files beside it where the browser allows it (Chromium with
// --allow-file-access-from-files), and fetch never does.
const name = new URLSearchParams(location.search).get('glb') || document.body.dataset.glb || 'crowd.glb';
const request = new XMLHttpRequest();
request.open('GET', name);
request.responseType = 'arraybuffer';
request.onload = () => {
  if (request.status === 200 || (request.status === 0 && request.response)) load(request.response);
  else report(`cannot fetch ${name} (HTTP ${request.status}): open a .glb with the button`, true);
};
request.onerror = () => report(`cannot fetch ${name} from here: open a .glb with the button, ` +
                               'or serve this folder (python3 -m http.server)');
request.send();

renderer.setAnimationLoop(() => {
  const dt = clock.getDelta();
  if (mixer) {
    const duration = clip.duration > 0 ? clip.duration : 1 / fps;
    if (playing) time = (time + dt) % (duration + 1 / fps);
    const f = Math.min(Math.round(time * fps), frames - 1);
    poseAt(Math.min(time, duration));
    showFrame(f);
    document.body.dataset.frame = String(f);
    if (walkerRoot) {
      const p = walkerRoot.getWorldPosition(new THREE.Vector3());
      document.body.dataset.root = `${p.x} ${p.y} ${p.z}`;
    }
    // Two frames drawn: the loop runs. Headless Chromium on SwiftShader, on a busy machine,
    // draws 100 bodies at about one frame a second of its virtual time.
    if (++shownFrames === 2) report(`playing: ${humanoids} humanoids, ${frames} frames`);
  }
  controls.update();
  renderer.render(scene, camera);
});
