// What the browser tests share: puppeteer-core (experiments/viewer/node_modules, installed by
// scripts/setup.sh) driving Debian's headless Chromium (CHROMIUM=... for another), and a page
// whose console errors and uncaught exceptions are collected as problems.
import {createRequire} from 'node:module';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../experiments/viewer/package.json'));
const puppeteer = require('puppeteer-core');

// Headless Chromium with `args` beside --no-sandbox.
export function launchChromium(args = []) {
  return puppeteer.launch({executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
                           headless: true, args: ['--no-sandbox', ...args]});
}

// A new page of width × height whose console errors and page errors go to `problems`.
export async function watchedPage(browser, width, height, problems) {
  const page = await browser.newPage();
  await page.setViewport({width, height});
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  return page;
}

// Closes the browser, prints the result with its problems as one JSON line, and exits 1 if
// there were any.
export async function report(browser, result, problems) {
  await browser.close();
  result.problems = problems;
  console.log(JSON.stringify(result));
  process.exit(problems.length ? 1 : 0);
}
