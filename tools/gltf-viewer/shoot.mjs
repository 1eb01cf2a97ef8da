// Serves this folder and a bake folder on a loopback port, opens view.html in headless
// Chromium (Debian's /usr/bin/chromium, through playwright-core) and saves a screenshot of
// material.glb of each bake folder rendered by three.js's GLTFLoader, side by side.
// Usage: node shoot.mjs OUT.png SIZE BAKE_DIR [BAKE_DIR ...]
import http from 'node:http';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const [out, size, ...bakes] = process.argv.slice(2);
if (!out || !size || bakes.length === 0) {
  console.error('usage: node shoot.mjs OUT.png SIZE BAKE_DIR [BAKE_DIR ...]');
  process.exit(2);
}
const here = path.dirname(fileURLToPath(import.meta.url));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.glb': 'model/gltf-binary' };
const server = http.createServer(async (req, res) => {
  const url = new URL(req.url, 'http://localhost');
  const rel = decodeURIComponent(url.pathname);
  // /bake/K/NAME is file NAME of the K-th bake folder; anything else is below this folder.
  const m = rel.match(/^\/bake\/(\d+)(\/.*)$/);
  const root = m ? path.resolve(bakes[Number(m[1])] ?? '/nonexistent') : here;
  const file = path.resolve(root, '.' + (m ? m[2] : rel));
  if (!file.startsWith(root + path.sep)) {
    res.writeHead(403).end();
    return;
  }
  try {
    const body = await readFile(file);
    res.writeHead(200, { 'content-type': types[path.extname(file)] || 'application/octet-stream' });
    res.end(body);
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const port = server.address().port;
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const n = Number(size);
  const page = await browser.newPage({ viewport: { width: n * bakes.length, height: n } });
  page.on('console', (m) => console.error('page:', m.text()));
  const query = bakes.map((_, k) => `file=/bake/${k}/material.glb`).join('&');
  await page.goto(`http://127.0.0.1:${port}/view.html?${query}&size=${n}`);
  await page.waitForFunction(() => document.title !== 'proctex glTF view', null, { timeout: 60000 });
  const title = await page.title();
  if (title !== 'ready') throw new Error(title);
  await page.locator('canvas').screenshot({ path: out });
} finally {
  await browser.close();
  server.close();
}
