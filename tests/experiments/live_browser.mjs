// Opens the live page of `socialagent stream --serve` in headless Chromium (puppeteer-core from
// experiments/viewer/node_modules, Debian's /usr/bin/chromium) while the stream runs and checks
// what a watcher sees: no console error, frames arriving by Server-Sent Events in order and
// still arriving a second later, both people drawn (pixels of both colours in the canvas), the
// drawn root where the newest frame line put it. Prints one JSON line; exit 1 on a failure.
//   node tests/experiments/live_browser.mjs URL [SCREENSHOT.png]
import {checkBothDrawn} from './canvas_colours.mjs';
import {launchChromium, report, watchedPage} from './chromium.mjs';

const [url, shot] = process.argv.slice(2);
const browser = await launchChromium(['--window-size=1100,800']);
const problems = [];
const result = {};
try {
  const page = await watchedPage(browser, 1100, 800, problems);
  const t0 = Date.now();
  await page.goto(url, {waitUntil: 'load'});
  await page.waitForFunction(() => window.liveState && (window.liveState.frames >= 15 &&
                                                        window.liveState.drawn > 0 ||
                                                        window.liveState.error),
                             {timeout: 30000});
  result.first_s = (Date.now() - t0) / 1000;
  const first = await page.evaluate(() => ({...window.liveState}));
  await new Promise((r) => setTimeout(r, 1500));
  const later = await page.evaluate(() => ({...window.liveState}));
  Object.assign(result, {frames_then: first.frames, frames_later: later.frames,
                         drawn: later.drawn, shown_time: later.shown_time, error: later.error});
  if (later.error) problems.push('live page: ' + later.error);
  if (!(later.frames > first.frames) && !later.ended)
    problems.push('no frame arrived in 1.5 s (' + first.frames + ' then ' + later.frames + ')');
  // The root as drawn at the newest frame against the frame line's own root (metres, scaled).
  result.root_error_m = await page.evaluate(() => {
    const live = window.live, p = live.people[0], f = p.frames - 1;
    p.pose(f / p.fps);
    p.holder.updateMatrixWorld(true);
    const drawn = p.root.getWorldPosition(new live.THREE.Vector3());
    const line = p.lastRoot;
    return line ? drawn.distanceTo(new live.THREE.Vector3(...line).multiplyScalar(
                      p.holder.scale.x)) : null;
  });
  if (!(result.root_error_m < 1e-4)) problems.push('root drawn off its line: ' + result.root_error_m);
  await checkBothDrawn(page, result, problems);
  if (shot) await page.screenshot({path: shot});
} catch (e) {
  problems.push(String(e.message || e));
}
await report(browser, result, problems);
