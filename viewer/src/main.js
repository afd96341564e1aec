// tritex's web viewer: one or two .glb files side by side with one shared (linked) camera,
// toggles for texture, patch boundaries, wireframe, flat patch colours and mip levels, the
// report beside each model, and drag and drop. Everything is served by `tritex view` from
// 127.0.0.1; the page fetches nothing else.
//
// Test hook: `window.tritex` = { ready, errors, frames, state(), set(toggles), rendered(),
// load(source, side) }; see viewer/scripts/browser-check.mjs.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { buildGeometry } from './geometry.js';
import { fragmentShader, vertexShader, MIP_COLOURS } from './shaders.js';
import { renderModelInfo } from './report.js';

const TOGGLES = ['texture', 'boundaries', 'wireframe', 'patches', 'mip'];
const BACKGROUND = 0x2e3440;
const FOV = 35;

const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(BACKGROUND, 1);
renderer.setScissorTest(true);

const camera = new THREE.PerspectiveCamera(FOV, 1, 0.01, 100);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = false;
controls.addEventListener('change', () => requestRender());

const toggles = { texture: true, boundaries: false, wireframe: false, patches: false, mip: false };
const models = [null, null]; // { scene, material, name, info, report }
const hook = {
  ready: false,
  errors: [],
  frames: 0,
  threeVersion: THREE.REVISION,
  state: () => ({ toggles: { ...toggles }, models: models.filter(Boolean).map((m) => m.summary) }),
  set: (values) => { setToggles(values); return hook.rendered(); },
  rendered: () => new Promise((resolve) => { pendingRendered.push(resolve); requestRender(); }),
  load: (source, side = 0, name = 'model.glb') => loadModel(source, side, name),
};
window.tritex = hook;
const pendingRendered = [];

// ---------------------------------------------------------------- toggles
function setToggles(values) {
  for (const [key, value] of Object.entries(values)) {
    if (!TOGGLES.includes(key)) throw new Error(`unknown toggle '${key}' (one of ${TOGGLES.join(', ')})`);
    toggles[key] = Boolean(value);
    document.getElementById(`toggle-${key}`).checked = toggles[key];
  }
  document.getElementById('mip-legend').hidden = !toggles.mip;
  for (const m of models) if (m) applyToggles(m.material);
  requestRender();
}

function applyToggles(material) {
  const u = material.uniforms;
  u.useTexture.value = toggles.texture ? 1 : 0;
  u.showBoundaries.value = toggles.boundaries ? 1 : 0;
  u.showWireframe.value = toggles.wireframe ? 1 : 0;
  u.flatPatches.value = toggles.patches ? 1 : 0;
  u.mipViz.value = toggles.mip ? 1 : 0;
}

for (const key of TOGGLES) {
  document.getElementById(`toggle-${key}`).addEventListener('change', (e) => {
    setToggles({ [key]: e.target.checked });
  });
}
document.getElementById('mip-legend').innerHTML = MIP_COLOURS
  .map((c, i) => `<span style="background:${c}">${i === MIP_COLOURS.length - 1 ? `${i}+` : i}</span>`)
  .join('');

// ---------------------------------------------------------------- rendering
let renderQueued = false;
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    render();
    // Resolve after the frame has reached the screen: one more animation frame.
    const waiting = pendingRendered.splice(0);
    if (waiting.length) requestAnimationFrame(() => waiting.forEach((r) => r()));
  });
}

function render() {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * renderer.getPixelRatio())
      || canvas.height !== Math.round(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
  }
  const shown = models.filter(Boolean);
  const n = Math.max(1, shown.length);
  const vw = w / n;
  camera.aspect = vw / h;
  camera.updateProjectionMatrix();
  if (shown.length === 0) {
    renderer.setViewport(0, 0, w, h);
    renderer.setScissor(0, 0, w, h);
    renderer.clear();
  }
  shown.forEach((m, i) => {
    const x = Math.round(i * vw);
    const width = Math.round((i + 1) * vw) - x;
    renderer.setViewport(x, 0, width, h);
    renderer.setScissor(x, 0, width, h);
    renderer.render(m.scene, camera);
  });
  hook.frames += 1;
}

new ResizeObserver(() => requestRender()).observe(canvas);

// ---------------------------------------------------------------- loading
const loader = new GLTFLoader();

async function loadModel(source, side, name, report = null) {
  const gltf = typeof source === 'string'
    ? await loader.loadAsync(source)
    : await loader.parseAsync(source, '');
  const meshes = [];
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
  if (meshes.length === 0) throw new Error(`${name}: the file has no mesh`);
  let map = null;
  for (const m of meshes) map = map || m.material.map || null;

  const scene = new THREE.Scene();
  const group = new THREE.Group();
  scene.add(group);
  const material = makeMaterial(map);
  let summary = { name, vertices: 0, triangles: 0, patches: 0, hasPatchId: false,
    texture: map ? [map.image.width, map.image.height] : null };
  const patchIds = new Set();
  for (const mesh of meshes) {
    const geometry = mesh.geometry.clone().applyMatrix4(mesh.matrixWorld);
    const built = buildGeometry(geometry);
    built.patchIds.forEach((p) => patchIds.add(p));
    summary.vertices += geometry.attributes.position.count;
    summary.triangles += built.triangles;
    summary.hasPatchId = summary.hasPatchId || built.hasPatchId;
    summary.boundaryEdges = (summary.boundaryEdges || 0) + built.boundaryEdges;
    group.add(new THREE.Mesh(built.geometry, material));
  }
  summary.patches = summary.hasPatchId ? patchIds.size : null;

  // Centre the model and scale it to a unit bounding sphere, so that one camera frames both.
  const box = new THREE.Box3().setFromObject(group);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  group.scale.setScalar(1 / (sphere.radius || 1));
  group.position.copy(sphere.center).multiplyScalar(-1 / (sphere.radius || 1));

  const previous = models[side];
  if (previous) disposeModel(previous);
  models[side] = { scene, material, name, summary, report };
  applyToggles(material);
  updatePanel();
  requestRender();
  return summary;
}

function makeMaterial(map) {
  const size = map && map.image ? new THREE.Vector2(map.image.width, map.image.height)
    : new THREE.Vector2(1, 1);
  return new THREE.ShaderMaterial({
    vertexShader,
    fragmentShader,
    side: THREE.DoubleSide,
    uniforms: {
      map: { value: map },
      texSize: { value: size },
      hasMap: { value: map ? 1 : 0 },
      useTexture: { value: 1 },
      showBoundaries: { value: 0 },
      showWireframe: { value: 0 },
      flatPatches: { value: 0 },
      mipViz: { value: 0 },
    },
    extensions: { derivatives: true },
  });
}

function disposeModel(m) {
  m.scene.traverse((o) => { if (o.isMesh) o.geometry.dispose(); });
  if (m.material.uniforms.map.value) m.material.uniforms.map.value.dispose();
  m.material.dispose();
}

function updatePanel() {
  const shown = models.filter(Boolean);
  document.getElementById('models').replaceChildren(
    ...shown.map((m, i) => renderModelInfo(m, shown.length > 1 ? ['left', 'right'][i] : null)),
  );
  document.getElementById('labels').replaceChildren(...(shown.length > 1 ? shown.map((m) => {
    const d = document.createElement('div');
    d.textContent = m.name;
    return d;
  }) : []));
}

function reportError(message) {
  hook.errors.push(String(message));
  const box = document.getElementById('errors');
  box.textContent = hook.errors.join('\n');
}

// ---------------------------------------------------------------- drag and drop, open
function sideAt(clientX) {
  const rect = canvas.getBoundingClientRect();
  return clientX - rect.left > rect.width / 2 ? 1 : 0;
}

async function openFiles(files, side) {
  const list = [...files];
  const glbs = list.filter((f) => f.name.toLowerCase().endsWith('.glb'));
  const reports = list.filter((f) => f.name.toLowerCase().endsWith('.json'));
  if (glbs.length === 0 && reports.length === 0) {
    reportError(`${list.map((f) => f.name).join(', ')}: drop a .glb file (or its .report.json)`);
    return;
  }
  try {
    for (const [k, f] of glbs.slice(0, 2).entries()) {
      const target = glbs.length > 1 ? k : side;
      const report = reports.find((r) => reportMatches(r.name, f.name)) || (glbs.length === 1 ? reports[0] : null);
      const json = report ? JSON.parse(await report.text()) : null;
      await loadModel(await f.arrayBuffer(), target, f.name, json);
    }
    if (glbs.length === 0) {
      const target = models[side] ? side : 0;
      if (!models[target]) throw new Error('open a .glb before its report');
      models[target].report = JSON.parse(await reports[0].text());
      updatePanel();
    }
  } catch (err) {
    reportError(err.message || err);
  }
}

function reportMatches(reportName, glbName) {
  const stem = glbName.replace(/\.glb$/i, '');
  return reportName === `${stem}.report.json` || reportName === `${glbName}.report.json`;
}

const dropHint = document.getElementById('drop-hint');
canvas.parentElement.addEventListener('dragover', (e) => { e.preventDefault(); dropHint.hidden = false; });
canvas.parentElement.addEventListener('dragleave', () => { dropHint.hidden = true; });
canvas.parentElement.addEventListener('drop', (e) => {
  e.preventDefault();
  dropHint.hidden = true;
  const side = models[0] ? sideAt(e.clientX) : 0;
  hook.dropped = openFiles(e.dataTransfer.files, side);
});
document.getElementById('open-file').addEventListener('change', (e) => {
  openFiles(e.target.files, models[0] && models[1] ? 1 : 0);
});

// ---------------------------------------------------------------- start
async function start() {
  const params = new URLSearchParams(window.location.search);
  if (params.has('show')) {
    const on = params.get('show').split(',').filter(Boolean);
    setToggles(Object.fromEntries(TOGGLES.map((k) => [k, on.includes(k)])));
  }
  const view = (params.get('view') || '').split(',').map(Number);
  const dir = view.length === 3 && view.every(Number.isFinite)
    ? new THREE.Vector3(...view).normalize() : new THREE.Vector3(1, 0.3, 0.45).normalize();
  camera.position.copy(dir.multiplyScalar(1.08 / Math.sin(THREE.MathUtils.degToRad(FOV / 2))));
  camera.lookAt(0, 0, 0);
  controls.update();

  let config = { models: [] };
  try {
    const res = await fetch('config.json', { cache: 'no-store' });
    if (res.ok) config = await res.json();
  } catch (err) {
    // Opened without the tritex server: start empty, drag and drop still works.
  }
  if (config.version) document.getElementById('version').textContent = config.version;
  const results = await Promise.allSettled(config.models.slice(0, 2).map(
    (m, i) => loadModel(m.url, i, m.name, m.report || null),
  ));
  results.forEach((r, i) => {
    if (r.status === 'rejected') reportError(`${config.models[i].name}: ${r.reason.message || r.reason}`);
  });
  await hook.rendered();
  hook.ready = true;
}

start().catch((err) => { reportError(err.message || err); hook.ready = true; });
