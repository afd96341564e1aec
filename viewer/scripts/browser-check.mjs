// Drive the viewer in Debian's Chromium (headless, WebGL through SwiftShader) with
// playwright-core, and write what a test needs to judge it by numbers:
//
//   node scripts/browser-check.mjs --single URL [--pair URL] --out DIR
//
// --single: a page serving one model (with its report). Screenshots of the canvas: the
//   default view, each toggle switched from the default, after an orbit drag, and after a
//   .glb is dropped on the right half (two models side by side, cameras linked), then after
//   an orbit drag of that pair. --pair: a page serving two models from the command line.
// DIR/result.json lists the screenshots, every request the page made, console and page
// errors, the page's state and the report panel's text. It exits 0 when it could drive the
// page at all; the judging is the pytest's (tests/viewer/test_browser.py).
//
// Chromium: $TRITEX_CHROMIUM or /usr/bin/chromium; playwright never downloads a browser.

import { chromium } from 'playwright-core';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const FLAGS = [
  '--headless', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox',
  '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync',
];
const TOGGLES = ['texture', 'boundaries', 'wireframe', 'patches', 'mip'];

function parseArgs(argv) {
  const args = { width: 1280, height: 800 };
  for (let i = 0; i < argv.length; i += 2) {
    const key = argv[i].replace(/^--/, '');
    args[key] = argv[i + 1];
  }
  if (!args.single || !args.out) {
    console.error('usage: node scripts/browser-check.mjs --single URL [--pair URL] --out DIR');
    process.exit(2);
  }
  return args;
}

const args = parseArgs(process.argv.slice(2));
mkdirSync(args.out, { recursive: true });
const result = { screenshots: {}, requests: [], consoleErrors: [], pageErrors: [], pages: {} };
const executablePath = process.env.TRITEX_CHROMIUM || '/usr/bin/chromium';

// A fresh profile each run: launch() makes a temporary --user-data-dir and removes it.
const browser = await chromium.launch({ executablePath, headless: true, args: FLAGS });
const t0 = Date.now();
try {
  const context = await browser.newContext({
    viewport: { width: Number(args.width), height: Number(args.height) },
    deviceScaleFactor: 1,
  });
  const page = await context.newPage();
  page.on('request', (r) => result.requests.push(r.url()));
  page.on('console', (m) => { if (m.type() === 'error') result.consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => result.pageErrors.push(String(e)));

  const shot = async (name) => {
    const file = join(args.out, `${name}.png`);
    await page.locator('#view').screenshot({ path: file });
    result.screenshots[name] = file;
  };
  const ready = async (url) => {
    await page.goto(url);
    await page.waitForFunction(() => window.tritex && window.tritex.ready, null, { timeout: 90000 });
  };
  const orbit = async (dx, dy) => {
    const box = await page.locator('#view').boundingBox();
    const x = box.x + box.width / 2;
    const y = box.y + box.height / 2;
    await page.mouse.move(x, y);
    await page.mouse.down();
    await page.mouse.move(x + dx / 2, y + dy / 2, { steps: 4 });
    await page.mouse.move(x + dx, y + dy, { steps: 4 });
    await page.mouse.up();
    await page.evaluate(() => window.tritex.rendered());
  };

  // ---- one model
  await ready(args.single);
  result.pages.single = {
    state: await page.evaluate(() => window.tritex.state()),
    errors: await page.evaluate(() => window.tritex.errors),
    panel: await page.locator('#models').innerText(),
    hasReport: await page.locator('#models .model.has-report').count(),
  };
  await page.screenshot({ path: join(args.out, 'page.png') });
  result.screenshots.page = join(args.out, 'page.png');
  await shot('default');
  for (const key of TOGGLES) {
    // Click the real checkbox, as a person would; then put it back.
    await page.click(`#toggle-${key}`);
    await page.evaluate(() => window.tritex.rendered());
    result.pages[`toggle-${key}`] = await page.evaluate(() => window.tritex.state().toggles);
    await shot(`toggle-${key}`);
    await page.click(`#toggle-${key}`);
    await page.evaluate(() => window.tritex.rendered());
  }
  await shot('default-again');
  await orbit(160, 40);
  await shot('orbit');

  // Drop the same .glb (fetched by the page from the server) on the right half.
  const box = await page.locator('#view').boundingBox();
  const dataTransfer = await page.evaluateHandle(async () => {
    const bytes = await (await fetch('model/0.glb')).arrayBuffer();
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], 'dropped.glb', { type: 'model/gltf-binary' }));
    return dt;
  });
  const at = { clientX: box.x + box.width * 0.75, clientY: box.y + box.height / 2 };
  await page.dispatchEvent('#stage', 'dragover', { dataTransfer, ...at });
  await page.dispatchEvent('#stage', 'drop', { dataTransfer, ...at });
  await page.waitForFunction(() => window.tritex.dropped !== undefined);
  await page.evaluate(async () => { await window.tritex.dropped; await window.tritex.rendered(); });
  result.pages.dropped = {
    state: await page.evaluate(() => window.tritex.state()),
    errors: await page.evaluate(() => window.tritex.errors),
    labels: await page.locator('#labels').innerText(),
  };
  await shot('dropped');
  await orbit(-120, 30);
  await shot('dropped-orbit');

  // ---- two models from the command line
  if (args.pair) {
    await ready(args.pair);
    result.pages.pair = {
      state: await page.evaluate(() => window.tritex.state()),
      errors: await page.evaluate(() => window.tritex.errors),
      labels: await page.locator('#labels').innerText(),
      panel: await page.locator('#models').innerText(),
    };
    await shot('pair');
    await page.click('#toggle-patches');
    await page.evaluate(() => window.tritex.rendered());
    await shot('pair-patches');
    await page.screenshot({ path: join(args.out, 'pair-page.png') });
    result.screenshots['pair-page'] = join(args.out, 'pair-page.png');
  }
  result.userAgent = await page.evaluate(() => navigator.userAgent);
  result.webgl = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
    return gl ? (info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : 'webgl2') : null;
  });
} finally {
  result.seconds = (Date.now() - t0) / 1000;
  writeFileSync(join(args.out, 'result.json'), JSON.stringify(result, null, 2));
  await browser.close();
}
