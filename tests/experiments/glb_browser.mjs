// Opens a .glb in headless Chromium with three.js's own GLTFLoader (r147, experiments/viewer's
// node_modules) and compares its joints with three.js's BVHLoader reading of the BVH files it
// was written from: the largest distance (m) between a glTF node and the BVH joint of the same
// name at sampled frames, and how far each person's joints move over the clip (animated, not
// still). Prints one JSON line; exit 1 on a failure.
//   node tests/experiments/glb_browser.mjs SCENE.glb A.bvh [B.bvh ...]
import {createRequire} from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const modules = path.join(here, '../../experiments/viewer/node_modules');
const require = createRequire(path.join(modules, '../package.json'));
const puppeteer = require('puppeteer-core');
const [glb, ...bvhs] = process.argv.slice(2);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox'],
});

// In the page: GLTFLoader on the file's bytes, BVHLoader on each BVH text (bvh_reference.js),
// both sampled with an AnimationMixer at the same times.
async function compare(glbBase64, texts) {
  const bytes = Uint8Array.from(atob(glbBase64), (c) => c.charCodeAt(0));
  const gltf = await new Promise((ok, fail) => new THREE.GLTFLoader().parse(bytes.buffer, '', ok, fail));
  const scene = gltf.scene;
  const mixer = new THREE.AnimationMixer(scene);
  if (gltf.animations.length) mixer.clipAction(gltf.animations[0]).play();
  const out = {people: scene.children.map((c) => c.name), animations: gltf.animations.length,
               duration_s: gltf.animations[0]?.duration, worst_m: 0, joints_compared: 0, travel_m: []};
  const a = new THREE.Vector3(), b = new THREE.Vector3();
  texts.forEach((text, i) => {
    const {bvh, holder, mixer: bm} = window.bvhReference(text);
    const person = scene.children[i];
    const frames = bvh.clip.tracks[0].times.length, dt = bvh.clip.duration / Math.max(1, frames - 1);
    let travel = 0;
    const first = new Map();
    for (const f of [0, 1, Math.floor(frames / 3), Math.floor(frames / 2), frames - 2]) {
      bm.setTime(f * dt);
      mixer.setTime(f * dt);
      holder.updateMatrixWorld(true);
      scene.updateMatrixWorld(true);
      for (const bone of bvh.skeleton.bones) {
        // GLTFLoader's names: PropertyBinding.sanitizeNodeName, then "_1", "_2" for repeats (the
        // second person's joints carry the first's names).
        const want = THREE.PropertyBinding.sanitizeNodeName(bone.name);
        let node = null;
        person.traverse((o) => {
          if (!node && (o.name === want || (o.name.startsWith(want + '_') &&
                                            /^\d+$/.test(o.name.slice(want.length + 1)))))
            node = o;
        });
        if (!node) continue;
        bone.getWorldPosition(a);
        node.getWorldPosition(b);
        if (a.distanceTo(b) > out.worst_m)
          out.worst = {person: i, joint: bone.name, frame: f, bvh: a.toArray(), glb: b.toArray()};
        out.worst_m = Math.max(out.worst_m, a.distanceTo(b));
        ++out.joints_compared;
        if (!first.has(bone.name)) first.set(bone.name, b.clone());
        else travel = Math.max(travel, first.get(bone.name).distanceTo(b));
      }
    }
    out.travel_m.push(travel);
  });
  return out;
}

const problems = [];
let result = {};
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  await page.goto('data:text/html,<p>glb</p>');
  for (const f of ['three/build/three.min.js', 'three/examples/js/loaders/GLTFLoader.js',
                   'three/examples/js/loaders/BVHLoader.js'])
    await page.addScriptTag({path: path.join(modules, f)});
  await page.addScriptTag({path: path.join(here, 'bvh_reference.js')});
  result = await page.evaluate(compare, fs.readFileSync(glb).toString('base64'),
                               bvhs.map((f) => fs.readFileSync(f, 'utf8')));
  if (result.people.length !== bvhs.length) problems.push(`people: ${result.people}`);
  if (!(result.worst_m < 1e-3)) problems.push(`joints differ by ${result.worst_m} m`);
  result.travel_m.forEach((t, i) => { if (!(t > 0.01)) problems.push(`person ${i} does not move`); });
} catch (e) {
  problems.push('failed: ' + (e.message || e));
} finally {
  await browser.close();
}
result.problems = problems;
console.log(JSON.stringify(result));
process.exit(problems.length ? 1 : 0);
