// Checks a motion.glb the way its users will read it and prints one JSON object:
// the Khronos glTF-Validator's counts (and first messages), then three.js's GLTFLoader's
// view of it — skin joint count and names, animation duration and key count, and every skin
// joint's world position at the frames asked for.
//
// Usage: node tests/gltf_check.mjs FILE.glb VIEWER_DIR [FRAME ...]
//   VIEWER_DIR: the folder holding node_modules/three and node_modules/gltf-validator (viewer/).
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [file, packages, ...frameArgs] = process.argv.slice(2);
if (!file || !packages) {
  console.error('usage: node gltf_check.mjs FILE.glb VIEWER_DIR [FRAME ...]');
  process.exit(2);
}
const moduleUrl = (relative) => pathToFileURL(path.join(packages, 'node_modules', relative)).href;
const validator = await import(moduleUrl('gltf-validator/index.js'));
const THREE = await import(moduleUrl('three/build/three.module.js'));
const { GLTFLoader } = await import(moduleUrl('three/examples/jsm/loaders/GLTFLoader.js'));

const bytes = new Uint8Array(readFileSync(file));
const report = await validator.validateBytes(bytes, { maxIssues: 50 });
const issues = report.issues;
const out = {
  validator: {
    errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, hints: issues.numHints,
    messages: issues.messages.filter((m) => m.severity <= 1).slice(0, 10).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
  },
};

const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
let skinned = null;
gltf.scene.traverse((object) => { if (object.isSkinnedMesh && !skinned) skinned = object; });
const bones = skinned ? skinned.skeleton.bones : [];
const clip = gltf.animations[0];
const times = clip ? clip.tracks[0].times : [];
out.joints = bones.length;
out.names = bones.map((b) => b.name);
out.duration = clip ? clip.duration : 0;
out.frames = times.length;
out.extras = (gltf.parser.json.animations?.[0] ?? {}).extras ?? {};
out.extras.modes = (out.extras.modes ?? []).length;  // the count is enough here
out.nodes = [];
gltf.scene.traverse((object) => { if (object.name) out.nodes.push(object.name); });
out.positions = {};
const mixer = new THREE.AnimationMixer(gltf.scene);
// Once and clamped, posed by setting the action's time and updating by 0: a repeating action
// (and mixer.setTime on a finished one) would show frame 0 at the clip's last key time.
const action = clip ? mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1) : null;
if (action) {
  action.clampWhenFinished = true;
  action.play();
}
for (const arg of frameArgs) {
  const frame = Number(arg);
  if (!(frame >= 0 && frame < times.length)) continue;
  action.time = times[frame];
  mixer.update(0);
  gltf.scene.updateMatrixWorld(true);
  out.positions[frame] = bones.map((b) => b.getWorldPosition(new THREE.Vector3()).toArray());
}
console.log(JSON.stringify(out));
