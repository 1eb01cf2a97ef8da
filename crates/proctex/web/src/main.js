// The proctex playground: the document text is the single source of truth; the editor,
// the parameter panel, the live view, the 3D preview and the analysis all follow it.
import { EditorView, basicSetup } from 'codemirror';
import { EditorState } from '@codemirror/state';
import { StreamLanguage } from '@codemirror/language';
import { toml } from '@codemirror/legacy-modes/mode/toml';
import { oneDark } from '@codemirror/theme-one-dark';
import { linter, setDiagnostics } from '@codemirror/lint';
import { autocompletion } from '@codemirror/autocomplete';
import { nodeCompletions } from './complete.js';
import { paramsFor, setParam, setSeed, currentNodeTable } from './params.js';
import { TileView } from './tiles.js';
import { encodeShare, decodeShare } from './share.js';

const $ = (id) => document.getElementById(id);
const status = (text) => { $('status').textContent = text; };

/** The app's state. */
const app = {
  registry: null,      // GET /api/nodes
  text: '',            // the document as last edited
  good: null,          // the last document that validated, and its outputs / nodes
  version: 0,          // bumped on every good document
  show: { output: null, node: null },
  t: 0,
  playing: false,
};
window.proctex = app; // for the browser tests

// ---------------------------------------------------------------------------------------
// Editor.

let editor;
let applyingControl = false;

function offsetOf(doc, line, column) {
  const l = doc.line(Math.min(Math.max(line, 1), doc.lines));
  return Math.min(l.from + Math.max(column - 1, 0), l.to);
}

function showError(err) {
  const box = $('error');
  if (!err) {
    box.hidden = true;
    box.textContent = '';
    return;
  }
  box.hidden = false;
  const where = err.line ? `line ${err.line}, column ${err.column ?? 1}: ` : '';
  box.textContent = where + (err.text ?? err.message);
}

async function validate(text) {
  const r = await fetch('/api/validate', { method: 'POST', body: text });
  const body = await r.json();
  return { ok: r.ok, status: r.status, body };
}

let validateTimer = 0;
function scheduleValidate() {
  clearTimeout(validateTimer);
  validateTimer = setTimeout(runValidate, 120);
}

async function runValidate() {
  const text = app.text;
  let v;
  try {
    v = await validate(text);
  } catch (e) {
    status('server unreachable');
    return;
  }
  if (text !== app.text) return; // a newer edit is on its way
  const diagnostics = [];
  if (!v.ok) {
    showError(v.body);
    if (v.body.line) {
      const from = offsetOf(editor.state.doc, v.body.line, v.body.column ?? 1);
      const to = Math.min(from + 1, editor.state.doc.length);
      diagnostics.push({ from, to: Math.max(to, from), severity: 'error', message: v.body.message });
    }
    editor.dispatch(setDiagnostics(editor.state, diagnostics));
    document.body.dataset.state = 'error';
    return;
  }
  showError(null);
  editor.dispatch(setDiagnostics(editor.state, []));
  app.good = { text, outputs: v.body.outputs, nodes: v.body.nodes };
  app.version += 1;
  updateOutputSelect();
  renderAll();
  document.body.dataset.state = 'ok';
}

function setText(text, { fromControl = false } = {}) {
  applyingControl = fromControl;
  editor.dispatch({ changes: { from: 0, to: editor.state.doc.length, insert: text } });
  applyingControl = false;
}

function makeEditor(initial) {
  editor = new EditorView({
    parent: $('editor'),
    state: EditorState.create({
      doc: initial,
      extensions: [
        basicSetup,
        oneDark,
        StreamLanguage.define(toml),
        autocompletion({ override: [(ctx) => nodeCompletions(ctx, app.registry)] }),
        linter(() => [], { delay: 1e9 }), // diagnostics come from /api/validate
        EditorView.updateListener.of((u) => {
          if (u.docChanged) {
            app.text = u.state.doc.toString();
            scheduleValidate();
          }
          if (u.docChanged || u.selectionSet) {
            if (!applyingControl) updateParams();
          }
        }),
      ],
    }),
  });
  app.text = initial;
  window.proctexEditor = editor;
}

// ---------------------------------------------------------------------------------------
// Parameter panel.

let panelTable = null;

function updateParams() {
  const state = editor.state;
  const line = state.doc.lineAt(state.selection.main.head).number;
  const table = currentNodeTable(app.text, line);
  const key = table ? table.name + ':' + table.type : '';
  if (panelTable && panelTable.key === key && document.activeElement?.closest?.('#params')) return;
  panelTable = { key };
  const root = $('params');
  root.textContent = '';
  // The document seed, always.
  const seedRow = document.createElement('div');
  seedRow.className = 'param';
  const seed = (app.text.match(/^seed\s*=\s*(\d+)/m) || [, '0'])[1];
  seedRow.innerHTML = `<label>document seed</label><div class="ctl"><input id="seed" type="number" min="0" value="${seed}"><button id="reroll" title="A new random seed">re-roll</button></div>`;
  root.appendChild(seedRow);
  seedRow.querySelector('#seed').addEventListener('change', (e) => {
    setText(setSeed(app.text, Number(e.target.value) || 0), { fromControl: true });
  });
  seedRow.querySelector('#reroll').addEventListener('click', () => {
    const s = Math.floor(Math.random() * 1e6);
    seedRow.querySelector('#seed').value = s;
    setText(setSeed(app.text, s), { fromControl: true });
  });
  if (!table || !app.registry) {
    $('params-title').textContent = 'Parameters (put the cursor in a [nodes.NAME] table)';
    return;
  }
  $('params-title').textContent = `${table.name} (${table.type})`;
  for (const c of paramsFor(app.text, table, app.registry)) {
    const row = document.createElement('div');
    row.className = 'param';
    row.dataset.key = c.key;
    const label = document.createElement('label');
    label.textContent = c.key;
    row.appendChild(label);
    const ctl = document.createElement('div');
    ctl.className = 'ctl';
    row.appendChild(ctl);
    const commit = (value) => setText(setParam(app.text, table, c.key, value), { fromControl: true });
    if (c.control === 'slider') {
      const range = document.createElement('input');
      range.type = 'range';
      range.min = c.min; range.max = c.max; range.step = c.step;
      range.value = c.value;
      const num = document.createElement('input');
      num.type = 'number';
      num.min = c.min; num.max = c.max; num.step = c.step;
      num.value = c.value;
      range.addEventListener('input', () => { num.value = range.value; commit(c.format(range.value)); });
      num.addEventListener('change', () => { range.value = num.value; commit(c.format(num.value)); });
      ctl.append(range, num);
    } else if (c.control === 'choice') {
      const sel = document.createElement('select');
      for (const w of c.choices) sel.add(new Option(w, w, false, w === c.value));
      sel.addEventListener('change', () => commit(JSON.stringify(sel.value)));
      ctl.append(sel);
    } else if (c.control === 'bool') {
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = c.value;
      box.addEventListener('change', () => commit(box.checked ? 'true' : 'false'));
      ctl.append(box);
    } else if (c.control === 'colours') {
      c.colours.forEach((hex, i) => {
        const pick = document.createElement('input');
        pick.type = 'color';
        pick.value = hex;
        pick.addEventListener('input', () => {
          setText(c.replace(app.text, i, pick.value), { fromControl: true });
        });
        ctl.append(pick);
      });
    }
    if (c.doc) {
      const d = document.createElement('div');
      d.className = 'doc';
      d.textContent = c.doc;
      row.appendChild(d);
    }
    root.appendChild(row);
  }
}

// ---------------------------------------------------------------------------------------
// Live view.

let view;

function updateOutputSelect() {
  const sel = $('output-select');
  const current = sel.value;
  sel.textContent = '';
  for (const o of app.good.outputs) sel.add(new Option(`output: ${o.name}`, 'o:' + o.name));
  for (const n of app.good.nodes) sel.add(new Option(`node: ${n.name} (${n.type})`, 'n:' + n.name));
  if ([...sel.options].some((o) => o.value === current)) sel.value = current;
  readShow();
}

function readShow() {
  const v = $('output-select').value || '';
  app.show = v.startsWith('n:') ? { output: null, node: v.slice(2) } : { output: v.slice(2) || null, node: null };
}

function renderAll() {
  if (!app.good) return;
  view.setSource({
    text: app.good.text,
    version: `${app.version}|${app.show.output}|${app.show.node}|${app.t}`,
    output: app.show.output,
    node: app.show.node,
    t: app.t,
  });
  const active = document.querySelector('.tabs .active').dataset.tab;
  if (active === '3d') renderPreview(1, 4);
  if (active === 'analysis') renderAnalysis();
}

// ---------------------------------------------------------------------------------------
// 3D preview.

const orbit = { yaw: 0, pitch: 0 };
let previewAbort = null;

async function renderPreview(...spps) {
  if (!app.good) return;
  for (const spp of spps) {
    previewAbort?.abort();
    previewAbort = new AbortController();
    const q = new URLSearchParams({
      width: 384, height: 384, spp, object: $('object-select').value,
      bump: $('bump').checked, yaw: orbit.yaw, pitch: orbit.pitch, t: app.t,
    });
    const started = performance.now();
    try {
      const r = await fetch('/api/preview?' + q, { method: 'POST', body: app.good.text, signal: previewAbort.signal });
      if (!r.ok) return;
      const img = await createImageBitmap(await r.blob());
      $('preview').getContext('2d').drawImage(img, 0, 0);
      $('preview').dataset.rendered = String(Number($('preview').dataset.rendered || 0) + 1);
      status(`3D ${spp} spp: ${(performance.now() - started).toFixed(0)} ms`);
    } catch (e) {
      if (e.name !== 'AbortError') status(String(e));
      return;
    }
  }
}

function setupOrbit() {
  const c = $('preview');
  let drag = null;
  c.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, ...orbit }; c.setPointerCapture(e.pointerId); });
  c.addEventListener('pointermove', (e) => {
    if (!drag) return;
    orbit.yaw = drag.yaw + (e.clientX - drag.x) * 0.5;
    orbit.pitch = Math.max(-89, Math.min(89, drag.pitch + (e.clientY - drag.y) * 0.5));
    renderPreview(1);
  });
  c.addEventListener('pointerup', () => { drag = null; renderPreview(4); });
  $('object-select').addEventListener('change', () => renderPreview(1, 4));
  $('bump').addEventListener('change', () => renderPreview(1, 4));
}

// ---------------------------------------------------------------------------------------
// Analysis.

let analysisAbort = null;

async function renderAnalysis() {
  if (!app.good) return;
  analysisAbort?.abort();
  analysisAbort = new AbortController();
  const q = new URLSearchParams({ size: 256, bins: 64, client: clientId + '-analysis' });
  if (app.show.output) q.set('output', app.show.output);
  if (app.show.node) q.set('node', app.show.node);
  let rep;
  try {
    const r = await fetch('/api/analyze?' + q, { method: 'POST', body: app.good.text, signal: analysisAbort.signal });
    if (!r.ok) return;
    rep = await r.json();
  } catch (e) {
    return;
  }
  drawHistogram(rep);
  drawSpectrum(rep);
  const s = rep.stats;
  const rows = [
    ['samples', rep.what], ['mean', s.mean.toFixed(4)], ['sd', s.sd.toFixed(4)],
    ['min', s.min.toFixed(4)], ['max', s.max.toFixed(4)],
    ['spectrum slope', rep.fit ? `${rep.fit.slope.toFixed(3)} (R² ${rep.fit.r_squared.toFixed(3)}, rings ${rep.fit.from}–${rep.fit.to})` : '—'],
    ['lag-1 autocorrelation', rep.autocorrelation ? `x ${rep.autocorrelation.x.toFixed(3)}, y ${rep.autocorrelation.y.toFixed(3)}` : '—'],
    ['render', `${rep.render_ms.toFixed(1)} ms`],
  ];
  $('stats').innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
}

function drawHistogram(rep) {
  const c = $('histogram');
  const g = c.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, c.width, c.height);
  const counts = rep.histogram.counts;
  const max = Math.max(...counts, 1);
  const w = c.width / counts.length;
  g.fillStyle = '#7aa2f7';
  counts.forEach((n, i) => { const h = (n / max) * (c.height - 16); g.fillRect(i * w, c.height - h, w - 1, h); });
  g.fillStyle = '#aaa';
  g.fillText(`histogram ${rep.histogram.lo.toFixed(3)} … ${rep.histogram.hi.toFixed(3)}`, 4, 12);
}

function drawSpectrum(rep) {
  const c = $('spectrum');
  const g = c.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, c.width, c.height);
  const p = rep.spectrum.map((v, k) => [k, v]).filter(([k, v]) => k >= 1 && v > 0);
  if (p.length < 2) return;
  const xs = p.map(([k]) => Math.log(k)), ys = p.map(([, v]) => Math.log(v));
  const [x0, x1] = [Math.min(...xs), Math.max(...xs)], [y0, y1] = [Math.min(...ys), Math.max(...ys)];
  const X = (x) => 30 + ((x - x0) / (x1 - x0 || 1)) * (c.width - 40);
  const Y = (y) => c.height - 20 - ((y - y0) / (y1 - y0 || 1)) * (c.height - 40);
  g.strokeStyle = '#9ece6a'; g.beginPath();
  xs.forEach((x, i) => (i ? g.lineTo(X(x), Y(ys[i])) : g.moveTo(X(x), Y(ys[i]))));
  g.stroke();
  g.fillStyle = '#aaa';
  g.fillText(`power spectrum (log-log)${rep.fit ? ', slope ' + rep.fit.slope.toFixed(2) : ''}`, 4, 12);
}

// ---------------------------------------------------------------------------------------
// Presets, files, share, export.

async function loadPreset(name) {
  const r = await fetch('/api/presets/' + encodeURIComponent(name));
  if (r.ok) setText(await r.text());
}

async function openGallery() {
  const dlg = $('presets-dialog');
  const grid = $('gallery');
  if (!grid.childElementCount) {
    const list = await (await fetch('/api/presets')).json();
    for (const p of list) {
      const b = document.createElement('button');
      b.title = p.description;
      const img = document.createElement('img');
      const label = document.createElement('span');
      label.textContent = p.name;
      b.append(img, label);
      b.addEventListener('click', () => { loadPreset(p.name); dlg.close(); });
      grid.appendChild(b);
      const text = await (await fetch('/api/presets/' + p.name)).text();
      fetch('/api/render?width=96&height=96', { method: 'POST', body: text })
        .then((r) => (r.ok ? r.blob() : null))
        .then((blob) => { if (blob) img.src = URL.createObjectURL(blob); });
    }
  }
  dlg.showModal();
}

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

async function exportAs(kind) {
  if (!app.good) return;
  const size = $('export-size').value;
  let url, name;
  if (kind === 'bake') {
    url = `/api/bake?size=${Math.min(Number(size), 1024)}`;
    name = 'material.zip';
  } else {
    const q = new URLSearchParams({ width: size, height: size, t: app.t, ...view.regionParams() });
    if (app.show.output) q.set('output', app.show.output);
    if (app.show.node) q.set('node', app.show.node);
    q.set('format', kind === 'exr' ? 'exr' : 'png');
    q.set('depth', kind === 'png16' ? '16' : '8');
    url = '/api/render?' + q;
    name = kind === 'exr' ? 'texture.exr' : 'texture.png';
  }
  status('exporting…');
  const r = await fetch(url, { method: 'POST', body: app.good.text });
  if (!r.ok) { status((await r.json()).message); return; }
  download(await r.blob(), name);
  status('exported ' + name);
}

async function share() {
  const frag = await encodeShare(app.text);
  const link = location.origin + location.pathname + '#doc=' + frag;
  history.replaceState(null, '', '#doc=' + frag);
  try { await navigator.clipboard.writeText(link); status('link copied'); } catch { status('link in the address bar'); }
  return link;
}
app.share = share;

// ---------------------------------------------------------------------------------------
// Start.

const clientId = Math.random().toString(36).slice(2);

async function start() {
  app.registry = await (await fetch('/api/nodes')).json();
  let initial = null;
  const m = location.hash.match(/^#doc=(.+)$/);
  if (m) {
    try { initial = await decodeShare(m[1]); } catch { initial = null; }
  }
  if (initial === null) initial = await (await fetch('/api/presets/marble')).text();
  makeEditor(initial);
  view = new TileView($('view'), {
    clientId,
    onStatus: status,
    onRegion: (r) => { $('region').textContent = r; },
  });
  app.view = view;
  setupOrbit();
  $('output-select').addEventListener('change', () => { readShow(); renderAll(); });
  $('reset-view').addEventListener('click', () => view.reset());
  $('time').addEventListener('input', () => {
    app.t = Number($('time').value);
    $('time-value').textContent = app.t.toFixed(2);
    renderAll();
  });
  $('play').addEventListener('click', () => {
    app.playing = !app.playing;
    $('play').textContent = app.playing ? '⏸' : '▶';
    let last = performance.now();
    const tick = (now) => {
      if (!app.playing) return;
      // The next frame is asked for once the current one is on screen: a frame that is
      // never finished would otherwise be aborted by the next, and nothing would show.
      if (!view.isComplete()) {
        requestAnimationFrame(tick);
        return;
      }
      const dt = Math.min((now - last) / 1000, 0.25);
      last = now;
      app.t = (app.t + dt) % Number($('time').max);
      $('time').value = app.t;
      $('time-value').textContent = app.t.toFixed(2);
      renderAll();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  document.querySelectorAll('.tabs button').forEach((b) => b.addEventListener('click', () => {
    document.querySelectorAll('.tabs button').forEach((x) => x.classList.toggle('active', x === b));
    document.querySelectorAll('.tab').forEach((t) => { t.hidden = t.id !== 'tab-' + b.dataset.tab; });
    renderAll();
  }));
  $('presets-button').addEventListener('click', openGallery);
  $('load-button').addEventListener('click', () => $('load-file').click());
  $('load-file').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    if (f && f.size < 256 * 1024) setText(await f.text());
  });
  $('save-button').addEventListener('click', () => {
    const json = app.text.trimStart().startsWith('{');
    download(new Blob([app.text], { type: 'text/plain' }), json ? 'texture.json' : 'texture.toml');
  });
  $('share-button').addEventListener('click', share);
  $('export-select').addEventListener('change', (e) => { const k = e.target.value; e.target.value = ''; if (k) exportAs(k); });
  updateParams();
  await runValidate();
}

start();
