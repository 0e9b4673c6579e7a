// Speaks into the live page of `socialagent stream --serve PORT --mic a` from headless Chromium
// (puppeteer-core from experiments/viewer/node_modules, Debian's /usr/bin/chromium) with a fake
// microphone that plays SPEECH.wav: clicks "Speak as person A" (a real click: the browser's
// audio needs a gesture), then checks what a speaker sees: the page's audio sent and taken,
// frames arriving in order and still arriving, both people drawn, the director's rounds
// received; then closes the page, which ends the stream's input. Prints one JSON line (first_s:
// from the click to the first frame; first_after_audio_s: from the stream's taking the first
// audio to the first frame; to_frames_s: to 15 frames drawn; stalled_s: how long the playhead
// stood waiting for frames); exit 1 on a failure.
// PEOPLE says who speaks on which page: "a" (the default), "a,b" (a stream with --mic a --mic b:
// a page per person, as two tabs) or "a+b" (one page, both people, each through its own input:
// the fake device lists three).
//   node tests/experiments/live_mic_browser.mjs URL SPEECH.wav [SECONDS] [SCREENSHOT.png] [PEOPLE]
import {checkBothDrawn} from './canvas_colours.mjs';
import {launchChromium, report, watchedPage} from './chromium.mjs';
import path from 'node:path';

const [url, speechArg, secondsArg, shot, peopleArg] = process.argv.slice(2);
const pagePeople = (peopleArg || 'a').split(',').map((p) => p.split('+'));
// Chromium's fake microphone plays silence, without a word, for a relative path or one with '..'.
const speech = path.resolve(speechArg);
const seconds = Number(secondsArg || 6);
const browser = await launchChromium(['--window-size=1100,800', '--use-fake-ui-for-media-stream',
                                      '--use-fake-device-for-media-stream',
                                      '--use-file-for-fake-audio-capture=' + speech]);
const problems = [];
const result = {};
try {
  const pages = [];
  for (const people of pagePeople) {
    const p = await watchedPage(browser, 1100, 800, problems);
    await p.goto(url, {waitUntil: 'load'});
    for (const person of people) await p.waitForSelector('#mic-' + person, {timeout: 10000});
    // The inputs listed (each person's select has its own at first).
    await p.waitForFunction((who) => who.every((w) => document.querySelector(
                                '#mic-device-' + w).options.length > 0), {timeout: 10000}, people);
    pages.push(p);
  }
  // The conversation starts with the last microphone's audio: the time counts from its click.
  let t0 = 0;
  for (let i = 0; i < pages.length; ++i) {
    await pages[i].bringToFront();  // a click waits for frames a background tab does not draw
    for (const person of pagePeople[i]) {
      t0 = Date.now();
      await pages[i].click('#mic-' + person);
    }
  }
  const page = pages[pages.length - 1];
  await page.waitForFunction(() => window.liveState.frames > 0 || window.liveState.error ||
                                   (window.liveState.mic && window.liveState.mic.refused),
                             {timeout: 30000});
  result.first_s = (Date.now() - t0) / 1000;
  await page.waitForFunction(() => window.liveState.frames >= 15 && window.liveState.drawn > 0 ||
                                   window.liveState.error ||
                                   (window.liveState.mic && window.liveState.mic.refused),
                             {timeout: 30000});
  result.to_frames_s = (Date.now() - t0) / 1000;
  const first = await page.evaluate(() => JSON.parse(JSON.stringify(window.liveState)));
  await new Promise((r) => setTimeout(r, seconds * 1000));
  const later = await page.evaluate(() => JSON.parse(JSON.stringify(window.liveState)));
  Object.assign(result, {frames_then: first.frames, frames_later: later.frames,
                         drawn: later.drawn, rounds: later.rounds, signals: later.signals,
                         mic: later.mic, error: later.error, delay_s: later.delay_s,
                         stalled_s: later.stalled_s,
                         first_after_audio_s: later.mic && later.mic.ms.first_kept !== undefined ?
                             (later.first_frame_ms - later.mic.t0 - later.mic.ms.first_kept) /
                                 1000 : null,
                         signals_line: await page.$eval('#live-signals', (e) => e.textContent)});
  if (later.error) problems.push('live page: ' + later.error);
  result.mics = [];
  const heard = pagePeople.flatMap((people, i) => people.map((person) => [pages[i], person]));
  for (const [p, person] of heard) {
    const mic = await p.evaluate((w) => (window.liveState.mics || {})[w], person);
    result.mics.push(mic);
    if (!mic || mic.refused) problems.push('microphone: ' + JSON.stringify(mic));
    else if (!(mic.peak > 0.05))
      problems.push('person ' + mic.person + "'s microphone gave silence (peak " + mic.peak + ')');
    else if (!(mic.kept_s > seconds / 2))
      problems.push('the stream took ' + mic.kept_s + ' s of person ' + mic.person +
                    "'s microphone in " + seconds + ' s');
  }
  if (!(later.frames > first.frames))
    problems.push('no frame arrived in ' + seconds + ' s (' + first.frames + ' then ' +
                  later.frames + ')');
  if (!(later.rounds > 0)) problems.push('no round event arrived');
  await checkBothDrawn(page, result, problems);
  if (shot) await page.screenshot({path: shot});
  const before = problems.length;
  for (const p of pages) await p.close();  // pagehide: each page ends its input
  // The first page closed ends the run, so another page's message in flight then is answered
  // 409 (audio after the end), which Chromium logs as a console error: expected here alone.
  const closing = problems.splice(before);
  problems.push(...closing.filter((m) => !m.includes('status of 409')));
} catch (e) {
  problems.push(String(e.message || e));
}
await report(browser, result, problems);
