// End-to-end tests of the playground in a real browser: Debian's headless Chromium driven
// by playwright-core. Starts `proctex serve` (the binary given as the first argument) on a
// free loopback port, runs every check, saves screenshots into the folder given second,
// and exits non-zero on the first failure. Run by crates/proctex/tests/playground.rs.
//
// Usage: node e2e/e2e.mjs PROCTEX_BINARY SCREENSHOT_DIR
import { spawn } from 'node:child_process';
import { mkdir } from 'node:fs/promises';
import path from 'node:path';
import { chromium } from 'playwright-core';

const [bin, shots] = process.argv.slice(2);
if (!bin || !shots) {
  console.error('usage: node e2e/e2e.mjs PROCTEX_BINARY SCREENSHOT_DIR');
  process.exit(2);
}
await mkdir(shots, { recursive: true });

function fail(msg) {
  throw new Error(msg);
}

// The server, on a free port: it prints its address.
const server = spawn(bin, ['serve', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const base = await new Promise((ok, no) => {
  let out = '';
  server.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/http:\/\/[0-9.:]+\//);
    if (m) ok(m[0]);
  });
  server.on('exit', (c) => no(new Error(`proctex serve exited with ${c}`)));
  setTimeout(() => no(new Error('proctex serve did not start')), 20000);
});

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'],
});

let passed = 0;
async function check(name, fn) {
  const started = Date.now();
  await fn();
  passed++;
  console.log(`ok - ${name} (${Date.now() - started} ms)`);
}

/** The view's pixels (RGBA bytes) once the current version is complete. */
async function viewPixels(page, previous) {
  await page.waitForFunction(
    (prev) => {
      const c = document.getElementById('view');
      return c.dataset.complete && c.dataset.complete !== prev;
    },
    previous ?? null,
    { timeout: 30000 },
  );
  return page.evaluate(() => {
    const c = document.getElementById('view');
    return {
      version: c.dataset.complete,
      data: Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data),
    };
  });
}

function distinct(px) {
  const seen = new Set();
  for (let i = 0; i < px.length; i += 4) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
  return seen.size;
}

function same(a, b) {
  return a.length === b.length && a.every((v, i) => v === b[i]);
}

async function editorText(page) {
  return page.evaluate(() => window.proctexEditor.state.doc.toString());
}

/** Puts the cursor right after `needle` and types `text` with the keyboard. */
async function typeAfter(page, needle, text, { select = 0 } = {}) {
  await page.evaluate(([n, sel]) => {
    const ed = window.proctexEditor;
    const at = ed.state.doc.toString().indexOf(n);
    if (at < 0) throw new Error('not in the document: ' + n);
    ed.dispatch({ selection: { anchor: at + n.length, head: at + n.length + sel } });
    ed.focus();
  }, [needle, select]);
  await page.keyboard.type(text);
}

try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(base);

  let first;
  await check('the page loads with a preset rendered', async () => {
    first = await viewPixels(page);
    if (distinct(first.data) < 50) fail(`the view is blank (${distinct(first.data)} colours)`);
    await page.screenshot({ path: path.join(shots, 'playground.png') });
  });

  let edited;
  await check('typing into the editor changes the picture', async () => {
    // frequency = 2.5 → 2.57
    await typeAfter(page, 'frequency = 2.5', '7');
    edited = await viewPixels(page, first.version);
    if (same(edited.data, first.data)) fail('the picture did not change');
    if (!(await editorText(page)).includes('frequency = 2.57')) fail('the text did not change');
  });

  await check('a syntax error shows its line and column and keeps the last good picture', async () => {
    const line = (await editorText(page)).split('\n').findIndex((l) => l.includes('octaves = 6')) + 1;
    await typeAfter(page, 'octaves = 6', ' oops');
    await page.waitForSelector('#error:not([hidden])', { timeout: 10000 });
    const msg = await page.textContent('#error');
    if (!new RegExp(`line ${line}, column \\d+`).test(msg)) fail(`no 'line ${line}, column' in: ${msg}`);
    await page.screenshot({ path: path.join(shots, 'syntax-error.png') });
    const still = await page.evaluate(() => {
      const c = document.getElementById('view');
      return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
    });
    if (!same(still, edited.data)) fail('the last good picture was replaced');
    // Undo the damage: back to the edited document.
    for (let i = 0; i < 5; i++) await page.keyboard.press('Backspace');
    await page.waitForSelector('#error[hidden]', { state: 'attached', timeout: 10000 });
  });

  let slid;
  await check('a slider changes the document text and the picture', async () => {
    const before = await viewPixels(page, null).catch(() => edited);
    await page.evaluate(() => {
      const ed = window.proctexEditor;
      const at = ed.state.doc.toString().indexOf('octaves = 6');
      ed.dispatch({ selection: { anchor: at } });
    });
    const slider = page.locator('.param[data-key="gain"] input[type=range]');
    await slider.waitFor({ timeout: 10000 });
    await slider.evaluate((el) => {
      el.value = String(Number(el.min) + 0.8 * (Number(el.max) - Number(el.min)));
      el.dispatchEvent(new Event('input', { bubbles: true }));
    });
    const text = await editorText(page);
    if (!/\ngain = [0-9.]+/.test(text)) fail('the slider did not write gain into the text');
    slid = await viewPixels(page, before.version);
    if (same(slid.data, before.data)) fail('the picture did not change with the slider');
    await page.screenshot({ path: path.join(shots, 'slider.png') });
  });

  await check('the node preview shows a different picture than the output', async () => {
    await page.selectOption('#output-select', 'n:turb');
    const node = await viewPixels(page, slid.version);
    if (same(node.data, slid.data)) fail('the node preview equals the output');
    if (distinct(node.data) < 20) fail('the node preview is blank');
    await page.screenshot({ path: path.join(shots, 'node-preview.png') });
    await page.selectOption('#output-select', 'o:color');
    await viewPixels(page, node.version);
  });

  await check('a share link opened in a fresh page reproduces the same picture', async () => {
    const here = await viewPixels(page, null).catch(() => null) ?? slid;
    const link = await page.evaluate(() => window.proctex.share());
    const fresh = await browser.newPage({ viewport: { width: 1440, height: 900 } });
    await fresh.goto(link);
    const there = await viewPixels(fresh);
    if (!same(there.data, here.data)) fail('the shared picture differs');
    const a = await editorText(page);
    const b = await editorText(fresh);
    if (a !== b) fail('the shared document differs');
    await fresh.close();
  });

  await check('the 3D preview renders', async () => {
    await page.click('.tabs button[data-tab="3d"]');
    await page.waitForFunction(() => Number(document.getElementById('preview').dataset.rendered || 0) >= 1, null, { timeout: 30000 });
    const px = await page.evaluate(() => {
      const c = document.getElementById('preview');
      return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
    });
    if (distinct(px) < 50) fail('the 3D preview is blank');
    await page.screenshot({ path: path.join(shots, 'preview-3d.png') });
  });

  await check('the analysis tab shows statistics and a spectrum slope', async () => {
    await page.click('.tabs button[data-tab="analysis"]');
    await page.waitForFunction(() => document.getElementById('stats').textContent.includes('slope'), null, { timeout: 30000 });
    const t = await page.textContent('#stats');
    if (!/spectrumslope-?[0-9]/.test(t.replace(/\s+/g, ''))) fail(`no slope in: ${t}`);
    await page.screenshot({ path: path.join(shots, 'analysis.png') });
  });

  // A small picture of the whole page for the README (deviceScaleFactor 0.6).
  const small = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 0.6 });
  const readme = await small.newPage();
  await readme.goto(base);
  await viewPixels(readme);
  await readme.evaluate(() => {
    const ed = window.proctexEditor;
    ed.dispatch({ selection: { anchor: ed.state.doc.toString().indexOf('octaves = 6') } });
  });
  await readme.locator('.param[data-key="gain"]').waitFor();
  await readme.screenshot({ path: path.join(shots, 'readme.png') });
  await small.close();

  if (errors.length) fail('errors in the page: ' + errors.join('; '));
  console.log(`${passed} checks passed`);
} finally {
  await browser.close();
  server.kill();
}
