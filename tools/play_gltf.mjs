// Plays an animation of a GLB with three.js (GLTFLoader + AnimationMixer, as a viewer does)
// and prints the world positions of nodes at the times asked.
//
//   node tools/play_gltf.mjs FILE.glb CASES.json
//
// CASES.json: {"clip": "compare", "nodes": [glTF node index, …], "times": [t0, t1, …]}. Prints
// {"duration": clip duration, "clips": [every clip's name], "positions": [[[x, y, z] per time]
// per node]} as one JSON document on stdout. Nodes are found by their glTF index
// (parser.associations), not by name.
import { readFileSync } from 'node:fs';

// What GLTFLoader expects of a browser (design notes, section 7).
globalThis.self = globalThis;
globalThis.ProgressEvent ??= class ProgressEvent {
  constructor(type, init = {}) {
    Object.assign(this, { type }, init);
  }
};

const THREE = await import('three');
const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');

const [file, casesFile] = process.argv.slice(2);
const cases = JSON.parse(readFileSync(casesFile, 'utf8'));
const bytes = readFileSync(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(buffer, '', ok, fail));

const byIndex = new Map();
gltf.scene.traverse((o) => {
  const a = gltf.parser.associations.get(o);
  if (a && a.nodes !== undefined && !byIndex.has(a.nodes)) byIndex.set(a.nodes, o);
});
const clip = gltf.animations.find((c) => c.name === cases.clip);
if (!clip) {
  console.error(`no clip named ${cases.clip}: ${gltf.animations.map((c) => c.name).join(', ')}`);
  process.exit(1);
}
const mixer = new THREE.AnimationMixer(gltf.scene);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce);
action.clampWhenFinished = true;
action.play();
const positions = cases.nodes.map(() => []);
for (const t of cases.times) {
  // A LoopOnce action pauses at its end: reset it before every jump.
  action.reset();
  action.play();
  mixer.setTime(t);
  gltf.scene.updateMatrixWorld(true);
  cases.nodes.forEach((n, i) => {
    const o = byIndex.get(n);
    if (!o) {
      console.error(`node ${n} is not in the scene`);
      process.exit(1);
    }
    positions[i].push(o.getWorldPosition(new THREE.Vector3()).toArray());
  });
}
process.stdout.write(JSON.stringify({
  duration: clip.duration,
  clips: gltf.animations.map((c) => c.name),
  positions,
}));
