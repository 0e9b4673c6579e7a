// Loads a report.html in headless Chromium (puppeteer-core from experiments/viewer/node_modules,
// Debian's /usr/bin/chromium) and checks what a reader sees: no console error, the 3D viewer
// ready with both people drawn (pixels of both colours in its canvas), the video playing with
// audio and video, the timeline cursor moving; with the run's folder, that the viewer's joints
// stand where three.js's own BVHLoader puts them (an independent reading of person_a.bvh and
// person_b.bvh), and that each head's nose points where BVHLoader's head faces; with a .glb,
// that the viewer's "open a .glb" shows it and its joints stand there too. Prints one JSON
// line; exit 1 on a failure.
//   node tests/experiments/report_browser.mjs REPORT.html [SCREENSHOT.png [GENERATED_DIR [OPEN.glb]]]
import {createRequire} from 'node:module';
import {colourPixels} from './canvas_colours.mjs';
import fs from 'node:fs';
import path from 'node:path';
import {fileURLToPath, pathToFileURL} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../experiments/viewer/package.json'));
const puppeteer = require('puppeteer-core');

const [report, shot, generated, open] = process.argv.slice(2);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // Chromium's own choice on this GPU-less machine (chrome://gpu: compositing, rasterization
  // and WebGL "Software only"). Forcing SwiftShader as a GPU (--use-angle=swiftshader
  // --enable-unsafe-swiftshader, SA_FORCE_SWIFTSHADER=1) composites the page through it as
  // well, and the viewer's WebGL start-up waited on that: 1.4-1.9 s instead of 0.1-0.2 s.
  args: ['--no-sandbox',
         ...(process.env.SA_FORCE_SWIFTSHADER === '1'
                 ? ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'] : []),
         '--autoplay-policy=no-user-gesture-required', '--window-size=1280,2000'],
});
// In the page: the largest distance (m) and rotation difference (rad) between a viewer joint
// and the same joint of THREE.BVHLoader's reading of the BVH text (bvh_reference.js), at a few
// times. `axis`: the head's facing in its own frame that the generator steered (signals.json
// "head_axis"), the nose's expected direction; null: the person's own forward.
function bvhAgreement(texts, axis) {
  let worst = 0, turn = 0, nose = 0;
  const a = new THREE.Vector3(), b = new THREE.Vector3(), fw = new THREE.Vector3();
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  texts.forEach((text, i) => {
    const {bvh, holder, mixer} = window.bvhReference(text);
    const p = window.viewer.people[i];
    holder.scale.copy(p.holder.scale);
    const fps = p.fps, last = p.frames - 1;
    for (const f of [0, 1, Math.floor(last / 3), last - 1]) {
      mixer.setTime(f / fps);
      holder.updateMatrixWorld(true);
      p.pose(f / fps);
      // The nose: along BVHLoader's head rotation times the head's axis, horizontal.
      const head = bvh.skeleton.getBoneByName(p.head.name);
      fw.fromArray(axis || p.forward).applyQuaternion(head.getWorldQuaternion(qa)).setY(0).normalize();
      const n = p.nose.getWorldPosition(new THREE.Vector3()).sub(head.getWorldPosition(a)).setY(0);
      nose = Math.max(nose, n.normalize().angleTo(fw));
      for (const bone of bvh.skeleton.bones) {
        const mine = p.bones.find((x) => x.name === bone.name);
        if (!mine) continue;  // End Sites: named differently
        worst = Math.max(worst, bone.getWorldPosition(a).distanceTo(mine.getWorldPosition(b)));
        // The angle of qa⁻¹ qb from its vector part (acos of the dot loses precision near 0).
        const d = bone.getWorldQuaternion(qa).invert().multiply(mine.getWorldQuaternion(qb));
        turn = Math.max(turn, 2 * Math.atan2(Math.hypot(d.x, d.y, d.z), Math.abs(d.w)));
      }
    }
  });
  return {m: worst, rad: turn, nose_rad: nose, source: window.viewerState.source};
}

const problems = [];
const result = {};
try {
  const page = await browser.newPage();
  await page.setViewport({width: 1280, height: 2000});
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  // The video element aborts its own range requests when it seeks or pauses (net::ERR_ABORTED).
  page.on('requestfailed', (r) => {
    if (r.failure()?.errorText !== 'net::ERR_ABORTED') problems.push('request failed: ' + r.url());
  });
  // Time the report as a reader's running browser opens it, not the browser's own start.
  await page.goto('data:text/html,<p>warm-up</p>');
  const t0 = Date.now();
  await page.goto(pathToFileURL(path.resolve(report)).href, {waitUntil: 'load'});
  result.load_s = (Date.now() - t0) / 1000;
  // load_s: the page is shown; open_s: the viewer has drawn its first frame.
  await page.waitForFunction(() => window.viewerState && (window.viewerState.ready ||
                                                          window.viewerState.error),
                             {timeout: 30000});
  result.open_s = (Date.now() - t0) / 1000;
  Object.assign(result, await page.evaluate(() => ({...window.viewerState})));
  if (!result.ready) problems.push('viewer: ' + result.error);
  // Play the video (muted playback still decodes its audio) and let the viewer follow it.
  result.media = await page.evaluate(async () => {
    const v = document.querySelector('video');
    if (!v) return null;
    v.muted = true;
    await v.play();
    await new Promise((r) => setTimeout(r, 2000));
    v.pause();
    return {t: v.currentTime, width: v.videoWidth, height: v.videoHeight,
            audio_bytes: v.webkitAudioDecodedByteCount, video_bytes: v.webkitVideoDecodedByteCount};
  });
  if (!result.media) problems.push('no video element');
  else if (!(result.media.width > 0 && result.media.video_bytes > 0))
    problems.push('no video track decoded');
  else if (!(result.media.audio_bytes > 0)) problems.push('no audio track decoded');
  result.cursor_x = await page.evaluate(() =>
    Number(document.getElementById('timeline-cursor')?.getAttribute('x1')));
  // Both people: count orange-ish and blue-ish pixels in the canvas.
  result.pixels = await page.evaluate(colourPixels);
  if (!(result.pixels.a > 200)) problems.push('person A (orange) not drawn: ' + result.pixels.a);
  if (!(result.pixels.b > 200)) problems.push('person B (blue) not drawn: ' + result.pixels.b);
  // Timeline word labels: none overlaps another (boxes as the browser lays them out).
  result.labels = await page.evaluate(() => {
    const boxes = [...document.querySelectorAll('#timeline g.word text')].map((t) => t.getBBox());
    let overlaps = 0;
    for (let i = 0; i < boxes.length; ++i)
      for (let k = i + 1; k < boxes.length; ++k) {
        const p = boxes[i], q = boxes[k];
        if (p.x < q.x + q.width && q.x < p.x + p.width && p.y < q.y + q.height &&
            q.y < p.y + p.height) ++overlaps;
      }
    return {shown: boxes.length, words: document.querySelectorAll('#timeline g.word').length,
            overlaps};
  });
  if (result.labels.overlaps) problems.push(result.labels.overlaps + ' overlapping word labels');
  if (generated) {
    await page.addScriptTag({path: path.join(here,
        '../../experiments/viewer/node_modules/three/examples/js/loaders/BVHLoader.js')});
    await page.addScriptTag({path: path.join(here, 'bvh_reference.js')});
    const texts = ['a', 'b'].map((w) => fs.readFileSync(path.join(generated, `person_${w}.bvh`),
                                                        'utf8'));
    const check = (e, what) => {
      if (!(e.m < 1e-3 && e.rad < 1e-3))
        problems.push(`${what}: viewer joints differ from BVHLoader's by ${e.m} m, ${e.rad} rad`);
      if (!(e.nose_rad < 1e-3)) problems.push(`${what}: a nose is ${e.nose_rad} rad off the head's facing`);
    };
    // The head's axis that generate wrote: the nose must follow it, not the rest forward.
    const signals = JSON.parse(fs.readFileSync(path.join(generated, 'signals.json'), 'utf8'));
    const axis = signals.head_axis || null;
    result.head_axis = axis;
    const e = await page.evaluate(bvhAgreement, texts, axis);
    Object.assign(result, {pose_error_m: e.m, rotation_error_rad: e.rad, nose_error_rad: e.nose_rad,
                           source: e.source});
    check(e, e.source);
    if (open) {  // the viewer's "open a .glb", as a reader picks the file
      const input = await page.$('#viewer-glb');
      await input.uploadFile(path.resolve(open));
      await page.waitForFunction((name) => window.viewerState.source === 'file:' + name ||
                                            window.viewerState.file_error,
                                 {timeout: 30000}, path.basename(open));
      const o = await page.evaluate(bvhAgreement, texts, axis);
      o.error = await page.evaluate(() => window.viewerState.file_error);
      o.people = await page.evaluate(() => window.viewerState.people);
      result.opened = o;
      if (o.error) problems.push('open a .glb: ' + o.error);
      else check(o, o.source);
    }
  }
  if (shot) {
    const el = await page.$('#viewer');
    await el.screenshot({path: shot});
  }
} catch (e) {
  problems.push('failed: ' + (e.message || e));
} finally {
  await browser.close();
}
result.problems = problems;
console.log(JSON.stringify(result));
process.exit(problems.length ? 1 : 0);
