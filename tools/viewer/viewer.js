// The crowd viewer's code (index.html): loads the .glb, plays its animation "crowd" at the
// file's key times, with orbit controls and a frame slider. Status and errors go to #status and
// to the page title, where the headless-Chromium test reads them (tests/viewer).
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
scene.add(new THREE.HemisphereLight(0xffffff, 0x404048, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(3, 6, 4);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.05, 500);
camera.position.set(-2, 3, 6);
const controls = new OrbitControls(camera, renderer.domElement);
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

let mixer = null, clip = null, fps = 60, frames = 1, time = 0, playing = true, humanoids = 0;
let shownFrames = 0;
const clock = new THREE.Clock();

function showFrame(f) {
  slider.value = String(f);
  frameText.textContent = `frame ${f} of ${frames - 1}`;
}

// Looks at the crowd: the box of every joint at frame 0.
function frameCamera(root) {
  mixer.setTime(0);
  root.updateMatrixWorld(true);
  const box = new THREE.Box3();
  const p = new THREE.Vector3();
  root.traverse((o) => { if (o.isBone) box.expandByPoint(o.getWorldPosition(p)); });
  const center = box.getCenter(new THREE.Vector3());
  const size = Math.max(box.getSize(new THREE.Vector3()).length(), 2);
  controls.target.copy(center);
  camera.position.copy(center).add(new THREE.Vector3(-0.35, 0.45, 0.8).multiplyScalar(size));
  controls.update();
}

function show(gltf) {
  clip = gltf.animations.find((a) => a.name === 'crowd') || gltf.animations[0];
  if (!clip) throw new Error('the file has no animation');
  const times = clip.tracks[0].times;
  frames = times.length;
  fps = frames > 1 ? (frames - 1) / (times[frames - 1] - times[0]) : 60;
  humanoids = gltf.parser.json.skins ? gltf.parser.json.skins.length : 0;
  scene.add(gltf.scene);
  mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(clip).play();
  slider.max = String(frames - 1);
  frameCamera(gltf.scene);
  time = 0;
  report(`loaded: ${humanoids} humanoids, ${frames} frames at ${fps.toFixed(0)} fps`);
}

function load(buffer) {
  new GLTFLoader().parse(buffer, '', show, (e) => report(`cannot read the file: ${e.message || e}`, true));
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
    mixer.setTime(Math.min(time, duration));
    showFrame(f);
    if (++shownFrames === 5) report(`playing: ${humanoids} humanoids, ${frames} frames`);
  }
  controls.update();
  renderer.render(scene, camera);
});
