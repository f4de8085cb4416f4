#!/usr/bin/env node
// Browser test of a `globe view` page in Debian's chromium (headless, software GL), driven by
// puppeteer-core from web/node_modules:
//   node view.test.mjs --globe BIN --dir REMESH_DIR --artifacts DIR [--web WEB_DIR]
// Checks: the page loads from file:// with no console error, page error or failed request; each
// of the three views is not blank (pixel statistics of its screenshot); the LOD slider changes
// the vertex count shown (to the level's count) and the picture; the wireframe toggle changes
// the picture; hovering the geometry image names the pixel and marks it on the remesh.
// Screenshots are kept in the artifacts directory. Prints one PASS/FAIL line per check and exits
// 1 on any failure, 77 (CTest: skipped) when chromium or puppeteer-core is missing.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const arg = (name, fallback) => {
  const i = process.argv.indexOf('--' + name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const globe = arg('globe');
const dir = arg('dir');
const artifacts = arg('artifacts', path.join(os.tmpdir(), 'globe-browser'));
const web = arg('web', path.join(here, '..', '..', 'web'));
const chromium = process.env.GLOBE_CHROMIUM || '/usr/bin/chromium';
if (!globe || !dir) {
  console.error('usage: view.test.mjs --globe BIN --dir REMESH_DIR --artifacts DIR [--web DIR]');
  process.exit(2);
}
let puppeteer;
try {
  puppeteer = createRequire(path.join(web, 'package.json'))('puppeteer-core');
} catch {
  console.log(`SKIP: puppeteer-core not installed in ${web} (run scripts/setup)`);
  process.exit(77);
}
if (!fs.existsSync(chromium)) {
  console.log(`SKIP: ${chromium} not found (apt-get install chromium; scripts/setup does)`);
  process.exit(77);
}

const started = Date.now();
fs.mkdirSync(artifacts, { recursive: true });
const page_path = path.join(artifacts, 'view.html');
execFileSync(globe, ['view', dir, '-o', page_path, '--quiet'], { stdio: 'inherit' });

let failures = 0;
function check(name, ok, detail) {
  const t = ((Date.now() - started) / 1000).toFixed(1);
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ': ' + detail : ''} [${t} s]`);
  if (!ok) ++failures;
}

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'globe-chromium-'));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         `--user-data-dir=${profile}`],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1500, height: 1000 });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('requestfailed', (r) => problems.push('request failed: ' + r.url().slice(0, 80)));
  await page.goto(pathToFileURL(page_path).href, { waitUntil: 'load', timeout: 60000 });
  await page.waitForFunction(() => document.body.dataset.ready === '1', { timeout: 60000 });
  await page.screenshot({ path: path.join(artifacts, 'view-page.png') });

  // Pixel statistics of a PNG screenshot, decoded by the browser itself.
  const stats = (png) => page.evaluate(async (b64) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let covered = 0;
    const levels = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) ++covered;
      levels.add(d[i] >> 2);
    }
    return { fraction: covered / (d.length / 4), levels: levels.size, pixels: d.length / 4 };
  }, Buffer.from(png).toString('base64'));
  const differing = (a, b) => page.evaluate(async (a64, b64) => {
    const load = async (s) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + s;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      c.getContext('2d').drawImage(img, 0, 0);
      return c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    };
    const x = await load(a64), y = await load(b64);
    let n = 0;
    for (let i = 0; i < x.length; i += 4)
      if (Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]) > 24) ++n;
    return n / (x.length / 4);
  }, Buffer.from(a).toString('base64'), Buffer.from(b).toString('base64'));
  // Runs `action` and waits until the page has drawn a frame after it.
  const act = async (action) => {
    const f = await page.evaluate(() => Number(document.body.dataset.frames || 0));
    await action();
    try {
      await page.waitForFunction((f0) => Number(document.body.dataset.frames || 0) > f0,
                                 { timeout: 20000 }, f);
    } catch {
      problems.push('no frame drawn after an action');
    }
  };
  const shot = async (name, file) =>
    (await page.$('#view-' + name)).screenshot({ path: path.join(artifacts, file) });

  for (const name of ['input', 'sphere', 'remesh']) {
    const s = await stats(await shot(name, `view-${name}.png`));
    check(`${name} view not blank`, s.fraction > 0.05 && s.levels > 16,
          `${(100 * s.fraction).toFixed(1)} % covered, ${s.levels} grey levels`);
  }

  const vertices = () => page.$eval('#lod-vertices', (e) => e.textContent);
  const full = await vertices();
  const fullShot = await shot('remesh', 'view-remesh-full.png');
  await page.focus('#lod');
  await act(() => page.keyboard.press('Home'));
  const coarse = await vertices();
  const expected = await page.evaluate(() => globeViewer.data.lod[0].vertices.toLocaleString('en-US'));
  const coarseShot = await shot('remesh', 'view-remesh-lod0.png');
  check('LOD slider changes the vertex count', coarse !== full && coarse === expected,
        `${full} -> ${coarse} (level 0 has ${expected})`);
  check('LOD slider changes the picture', (await differing(fullShot, coarseShot)) > 0.01);
  await act(() => page.keyboard.press('End'));
  check('LOD slider returns to the remesh', (await vertices()) === full);

  const before = await shot('remesh', 'view-remesh-shaded.png');
  await act(() => page.click('#wireframe'));
  const after = await shot('remesh', 'view-remesh-wireframe.png');
  const changed = await differing(before, after);
  check('wireframe toggle changes the picture', changed > 0.02,
        `${(100 * changed).toFixed(1)} % of the pixels`);
  await act(() => page.click('#wireframe'));

  const gim = await page.$('#gim');
  const box = await gim.boundingBox();
  const plain = await shot('remesh', 'view-remesh-nomarker.png');
  await act(() => page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.4));
  const text = await page.$eval('#pixel', (e) => e.textContent);
  const marked = await shot('remesh', 'view-remesh-marker.png');
  check('hovering the geometry image names the pixel', /^pixel \(\d+, \d+\)/.test(text), text);
  check('hovering marks the pixel on the remesh', (await differing(plain, marked)) > 0.0005);

  check('no console errors', problems.length === 0, problems.slice(0, 3).join(' | '));
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
const seconds = ((Date.now() - started) / 1000).toFixed(1);
console.log(`${failures ? 'FAIL' : 'PASS'} browser view test (${failures} failures, ${seconds} s, ` +
            `screenshots in ${artifacts})`);
process.exit(failures ? 1 : 0);
