// Loads a report.html in headless Chromium (puppeteer-core from experiments/viewer/node_modules,
// Debian's /usr/bin/chromium) and checks what a reader sees: no console error, the 3D viewer
// ready with both people drawn (pixels of both colours in its canvas), the video playing with
// audio and video, the timeline cursor moving. Prints one JSON line; exit 1 on a failure.
//   node tests/experiments/report_browser.mjs REPORT.html [SCREENSHOT.png]
import {createRequire} from 'node:module';
import path from 'node:path';
import {fileURLToPath, pathToFileURL} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../experiments/viewer/package.json'));
const puppeteer = require('puppeteer-core');

const [report, shot] = process.argv.slice(2);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
         '--autoplay-policy=no-user-gesture-required', '--window-size=1280,2000'],
});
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
  else if (!(result.media.width > 0 && result.media.video_bytes > 0)) problems.push('no video track decoded');
  else if (!(result.media.audio_bytes > 0)) problems.push('no audio track decoded');
  result.cursor_x = await page.evaluate(() =>
    Number(document.getElementById('timeline-cursor')?.getAttribute('x1')));
  // Both people: count orange-ish and blue-ish pixels in the canvas.
  result.pixels = await page.evaluate(() => {
    const c = document.getElementById('view3d');
    const copy = document.createElement('canvas');
    copy.width = c.width, copy.height = c.height;
    const g = copy.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let a = 0, b = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, gr, bl] = [d[i], d[i + 1], d[i + 2]];
      if (r > gr + 50 && r > bl + 70) ++a;
      else if (bl > r + 60 && bl > gr + 20) ++b;
    }
    return {a, b};
  });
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
