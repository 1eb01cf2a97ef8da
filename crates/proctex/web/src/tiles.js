// The live view over the infinite domain: tiles on a power-of-two grid, each rendered on
// demand by POST /api/render, coarse (32²) first and then refined (128²). Panning reuses
// the tiles already rendered; a new document version aborts every request of the old one
// (the server stops those renders when their connections close).

const TILE = 128;        // full tile resolution, and about its size on screen
const COARSE = 32;
const MAX_IN_FLIGHT = 4;
const MAX_CACHE = 600;

export class TileView {
  constructor(canvas, { clientId, onStatus, onRegion }) {
    this.canvas = canvas;
    this.g = canvas.getContext('2d');
    this.onStatus = onStatus;
    this.onRegion = onRegion;
    this.clientId = clientId;
    this.cache = new Map();
    this.queue = [];
    this.inFlight = 0;
    this.abort = new AbortController();
    this.source = null;
    this.reset(false);
    this.setupInput();
  }

  reset(draw = true) {
    this.cx = 0.5;
    this.cy = 0.5;
    this.s = 1; // domain width shown
    if (draw) this.update();
  }

  regionParams() {
    const h = this.s / 2;
    return { x0: this.cx - h, y0: this.cy - h, x1: this.cx + h, y1: this.cy + h };
  }

  setSource(source) {
    if (this.source && this.source.version === source.version) return;
    this.abort.abort();
    this.abort = new AbortController();
    this.queue = [];
    this.inFlight = 0;
    this.source = source;
    this.started = performance.now();
    this.firstCoarse = null;
    this.canvas.dataset.complete = '';
    this.update();
  }

  /** Whether every visible tile of the current source is on screen at full resolution. */
  isComplete() {
    return !this.source || this.canvas.dataset.complete === this.source.version;
  }

  level() {
    // Tiles of domain size T = 2^k, about a quarter of the view wide.
    return Math.round(Math.log2(this.s / 4));
  }

  visibleTiles() {
    const k = this.level();
    const T = Math.pow(2, k);
    const r = this.regionParams();
    const tiles = [];
    for (let iy = Math.floor(r.y0 / T); iy * T < r.y1; iy++) {
      for (let ix = Math.floor(r.x0 / T); ix * T < r.x1; ix++) tiles.push({ k, ix, iy, T });
    }
    return tiles;
  }

  key(t, res) {
    return `${this.source.version}|${t.k}|${t.ix}|${t.iy}|${res}`;
  }

  update() {
    if (!this.source) return;
    const r = this.regionParams();
    this.onRegion(`x ${r.x0.toFixed(3)}…${r.x1.toFixed(3)}, y ${r.y0.toFixed(3)}…${r.y1.toFixed(3)}`);
    const tiles = this.visibleTiles();
    this.queue = [];
    for (const res of [COARSE, TILE]) {
      for (const t of tiles) {
        const key = this.key(t, res);
        if (!this.cache.has(key)) this.queue.push({ t, res, key });
      }
    }
    this.draw();
    this.pump();
  }

  draw() {
    const { g, canvas } = this;
    const W = canvas.width;
    const r = this.regionParams();
    g.fillStyle = '#000';
    g.fillRect(0, 0, W, W);
    let full = 0;
    const tiles = this.visibleTiles();
    for (const t of tiles) {
      const img = this.cache.get(this.key(t, TILE)) || this.cache.get(this.key(t, COARSE));
      if (this.cache.has(this.key(t, TILE))) full++;
      if (!img) continue;
      const x = ((t.ix * t.T - r.x0) / this.s) * W;
      const y = ((r.y1 - (t.iy + 1) * t.T) / this.s) * W;
      const size = (t.T / this.s) * W;
      g.imageSmoothingEnabled = true;
      g.drawImage(img, Math.round(x), Math.round(y), Math.round(x + size) - Math.round(x), Math.round(y + size) - Math.round(y));
    }
    if (full === tiles.length && tiles.length) {
      if (this.canvas.dataset.complete !== this.source.version) {
        const ms = performance.now() - this.started;
        this.canvas.dataset.complete = this.source.version;
        this.onStatus(`frame ${ms.toFixed(0)} ms (first coarse ${this.firstCoarse?.toFixed(0) ?? '—'} ms), ${tiles.length} tiles`);
      }
    }
  }

  pump() {
    while (this.inFlight < MAX_IN_FLIGHT && this.queue.length) {
      const job = this.queue.shift();
      if (this.cache.has(job.key)) continue;
      this.inFlight++;
      this.fetchTile(job).finally(() => {
        this.inFlight = Math.max(0, this.inFlight - 1);
        this.pump();
      });
    }
  }

  async fetchTile({ t, res, key }) {
    const src = this.source;
    const signal = this.abort.signal;
    const q = new URLSearchParams({
      width: res, height: res,
      x0: t.ix * t.T, y0: t.iy * t.T, x1: (t.ix + 1) * t.T, y1: (t.iy + 1) * t.T,
      t: src.t,
    });
    if (src.output) q.set('output', src.output);
    if (src.node) q.set('node', src.node);
    try {
      const r = await fetch('/api/render?' + q, { method: 'POST', body: src.text, signal });
      if (!r.ok || src !== this.source) return;
      const img = await createImageBitmap(await r.blob());
      if (src !== this.source) return;
      this.cache.set(key, img);
      if (this.cache.size > MAX_CACHE) this.cache.delete(this.cache.keys().next().value);
      if (res === COARSE && this.firstCoarse === null) this.firstCoarse = performance.now() - this.started;
      this.draw();
    } catch (e) {
      if (e.name !== 'AbortError') this.onStatus(String(e));
    }
  }

  setupInput() {
    const c = this.canvas;
    let drag = null;
    c.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, cx: this.cx, cy: this.cy };
      c.setPointerCapture(e.pointerId);
    });
    c.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const k = this.s / c.clientWidth;
      this.cx = drag.cx - (e.clientX - drag.x) * k;
      this.cy = drag.cy + (e.clientY - drag.y) * k;
      this.update();
    });
    c.addEventListener('pointerup', () => { drag = null; });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const rect = c.getBoundingClientRect();
      const fx = (e.clientX - rect.left) / rect.width - 0.5;
      const fy = 0.5 - (e.clientY - rect.top) / rect.height;
      const px = this.cx + fx * this.s, py = this.cy + fy * this.s;
      const f = e.deltaY > 0 ? 1.25 : 0.8;
      this.s = Math.min(Math.max(this.s * f, 1e-4), 1e4);
      this.cx = px - fx * this.s;
      this.cy = py - fy * this.s;
      this.update();
    }, { passive: false });
  }
}
