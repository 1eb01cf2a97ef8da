// The parameter panel's view of the document text: which node table the cursor is in,
// the controls for its parameters (from the node registry), and the text edits they make.
// The text stays the single source of truth: a control rewrites one `key = value` line.

const HEADER = /^\s*\[\s*nodes\.([A-Za-z0-9_-]+)\s*\]\s*(#.*)?$/;
const ANY_HEADER = /^\s*\[/;

/** The `[nodes.NAME]` table around 1-based `line`: { name, type, start, end } (0-based
 *  line indices, end exclusive), or null. */
export function currentNodeTable(text, line) {
  const lines = text.split('\n');
  let start = -1;
  for (let i = Math.min(line - 1, lines.length - 1); i >= 0; i--) {
    if (HEADER.test(lines[i])) { start = i; break; }
    if (ANY_HEADER.test(lines[i])) return null;
  }
  if (start < 0) return null;
  let end = lines.length;
  for (let i = start + 1; i < lines.length; i++) {
    if (ANY_HEADER.test(lines[i])) { end = i; break; }
  }
  const name = lines[start].match(HEADER)[1];
  let type = null;
  for (let i = start + 1; i < end; i++) {
    const m = lines[i].match(/^\s*type\s*=\s*"([a-z_0-9]+)"/);
    if (m) { type = m[1]; break; }
  }
  return type ? { name, type, start, end } : null;
}

function valueLine(lines, table, key) {
  const re = new RegExp('^(\\s*' + key + '\\s*=\\s*)(.*?)(\\s*(#.*)?)$');
  for (let i = table.start + 1; i < table.end; i++) {
    const m = lines[i].match(re);
    if (m) return { index: i, prefix: m[1], value: m[2], suffix: m[3] };
  }
  return null;
}

const decimals = (step) => Math.max(0, -Math.floor(Math.log10(step)));

/** The controls of the table's parameters that a control can edit. */
export function paramsFor(text, table, registry) {
  const spec = registry.nodes.find((n) => n.name === table.type);
  if (!spec) return [];
  const lines = text.split('\n');
  const out = [];
  for (const p of spec.params) {
    const cur = valueLine(lines, table, p.name);
    const raw = cur ? cur.value : null;
    if (p.type === 'number' || p.type === 'integer') {
      const v = raw !== null ? Number(raw) : typeof p.default === 'number' ? p.default : NaN;
      if (raw !== null && !Number.isFinite(v)) continue;
      const value = Number.isFinite(v) ? v : 0;
      const lo = Number.isFinite(p.min) && p.min !== null ? p.min : Math.min(0, value);
      let hi = Number.isFinite(p.max) && p.max !== null ? p.max : null;
      if (hi === null || hi - lo > 1e6) hi = lo + Math.max(10 * Math.abs(p.default ?? 1), 2 * Math.abs(value), 1);
      const step = p.type === 'integer' ? 1 : Math.pow(10, Math.floor(Math.log10((hi - lo) / 200)));
      const fmt = p.type === 'integer'
        ? (s) => String(Math.round(Number(s)))
        : (s) => { const n = Number(s); const t = n.toFixed(decimals(step)); return t.includes('.') ? t : t + '.0'; };
      out.push({ key: p.name, control: 'slider', min: lo, max: hi, step, value, format: fmt, doc: p.doc });
    } else if (p.type === 'choice') {
      const value = raw !== null ? raw.replace(/^"|"$/g, '') : p.default;
      out.push({ key: p.name, control: 'choice', choices: p.choices, value, doc: p.doc });
    } else if (p.type === 'bool') {
      const value = raw !== null ? raw === 'true' : Boolean(p.default);
      out.push({ key: p.name, control: 'bool', value, doc: p.doc });
    } else if (p.type === 'stops') {
      const body = lines.slice(table.start + 1, table.end).join('\n');
      const colours = [...body.matchAll(/color\s*=\s*"(#[0-9a-fA-F]{6})"/g)].map((m) => m[1].toLowerCase());
      if (colours.length) {
        out.push({
          key: p.name, control: 'colours', colours, doc: p.doc,
          replace: (t, i, hex) => replaceColour(t, table, i, hex),
        });
      }
    }
  }
  return out;
}

/** `text` with `key = valueText` set in `table` (inserted after its type line if absent). */
export function setParam(text, table, key, valueText) {
  const lines = text.split('\n');
  const cur = valueLine(lines, table, key);
  if (cur) {
    lines[cur.index] = cur.prefix + valueText + cur.suffix;
  } else {
    const t = valueLine(lines, table, 'type');
    lines.splice((t ? t.index : table.start) + 1, 0, `${key} = ${valueText}`);
  }
  return lines.join('\n');
}

function replaceColour(text, table, i, hex) {
  const lines = text.split('\n');
  let k = 0;
  for (let l = table.start + 1; l < table.end; l++) {
    lines[l] = lines[l].replace(/(color\s*=\s*")(#[0-9a-fA-F]{6})(")/g, (all, a, _c, b) => (k++ === i ? a + hex + b : all));
  }
  return lines.join('\n');
}

/** `text` with the document seed set. */
export function setSeed(text, seed) {
  if (/^seed\s*=\s*\d+/m.test(text)) return text.replace(/^seed\s*=\s*\d+/m, `seed = ${seed}`);
  return text.replace(/^(format\s*=.*)$/m, `$1\nseed = ${seed}`);
}
