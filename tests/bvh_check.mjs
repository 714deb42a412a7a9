// Reads a BVH file with three.js's BVHLoader (what a web viewer would use) and prints, as
// JSON, the bone count, the frame count and every bone's world position at the frames
// asked for, so motion_test can compare them with the motion's joint positions.
//
// Usage: node tests/bvh_check.mjs FILE.bvh THREE_DIR [FRAME ...]
//   THREE_DIR: a folder holding node_modules/three (npm install three there).
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [file, threeDir, ...frameArgs] = process.argv.slice(2);
if (!file || !threeDir) {
  console.error('usage: node bvh_check.mjs FILE.bvh THREE_DIR [FRAME ...]');
  process.exit(2);
}
const moduleUrl = (relative) => pathToFileURL(path.join(threeDir, 'node_modules', 'three', relative)).href;
const THREE = await import(moduleUrl('build/three.module.js'));
const { BVHLoader } = await import(moduleUrl('examples/jsm/loaders/BVHLoader.js'));

const result = new BVHLoader().parse(readFileSync(file, 'utf8'));
const bones = result.skeleton.bones;
const clip = result.clip;
const byName = new Map(bones.filter((b) => b.name !== 'ENDSITE').map((b) => [b.name, b]));
const frameCount = clip.tracks.length ? clip.tracks[0].times.length : 0;
const times = clip.tracks.length ? clip.tracks[0].times : [];

// Applies each track's value at `time` (exact key times: no blending).
function pose(time) {
  for (const track of clip.tracks) {
    // ".bones[NAME].position" in older releases, "NAME.position" in newer ones.
    const match = /^(?:\.bones\[(.+)\]|(.+))\.(position|quaternion)$/.exec(track.name);
    if (!match) throw new Error('unexpected track ' + track.name);
    const bone = byName.get(match[1] ?? match[2]);
    if (!bone) throw new Error('track for an unknown bone: ' + track.name);
    const interpolant = track.createInterpolant();
    const value = interpolant.evaluate(time);
    if (match[3] === 'position') bone.position.fromArray(value);
    else bone.quaternion.fromArray(value);
  }
  bones[0].updateMatrixWorld(true);
}

const out = {
  bones: bones.length,
  end_sites: bones.filter((b) => b.name === 'ENDSITE').length,
  frames: frameCount,
  names: bones.map((b) => b.name),
  parents: bones.map((b) => (b.parent && b.parent.isBone ? b.parent.name : null)),
  positions: {},
};
for (const arg of frameArgs) {
  const frame = Number(arg);
  if (!(frame >= 0 && frame < frameCount)) continue;
  pose(times[frame]);
  out.positions[frame] = bones.map((b) => b.getWorldPosition(new THREE.Vector3()).toArray());
}
console.log(JSON.stringify(out));
