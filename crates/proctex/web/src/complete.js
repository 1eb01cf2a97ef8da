// Completion from the node registry: node types after `type = "`, parameter names at the
// start of a line in a node table, choice words after `key = "`, material roles in
// `[material]`, and the document's own keys at the top.
import { currentNodeTable } from './params.js';

export function nodeCompletions(ctx, registry) {
  if (!registry) return null;
  const line = ctx.state.doc.lineAt(ctx.pos);
  const before = line.text.slice(0, ctx.pos - line.from);
  let m = before.match(/type\s*=\s*"([a-z_0-9]*)$/);
  if (m) {
    return {
      from: ctx.pos - m[1].length,
      options: registry.nodes.map((n) => ({ label: n.name, type: 'class', detail: n.family, info: n.summary })),
      validFor: /^[a-z_0-9]*$/,
    };
  }
  const text = ctx.state.doc.toString();
  const table = currentNodeTable(text, line.number);
  const spec = table && registry.nodes.find((n) => n.name === table.type);
  m = before.match(/([a-z_0-9]+)\s*=\s*"([a-z_0-9]*)$/);
  if (m && spec) {
    const p = spec.params.find((q) => q.name === m[1]);
    if (p && p.type === 'choice') {
      return { from: ctx.pos - m[2].length, options: p.choices.map((c) => ({ label: c, type: 'enum' })) };
    }
  }
  m = before.match(/^\s*([a-z_0-9]*)$/);
  if (!m || (!m[1] && !ctx.explicit)) return null;
  const from = ctx.pos - m[1].length;
  if (spec) {
    return {
      from,
      options: spec.params.map((p) => ({
        label: p.name, type: 'property', detail: p.type, info: p.doc, apply: p.name + ' = ',
      })),
    };
  }
  // Which top-level table are we in?
  const lines = text.split('\n').slice(0, line.number - 1).reverse();
  const header = lines.find((l) => /^\s*\[/.test(l));
  if (header && /^\s*\[\s*material\s*\]/.test(header)) {
    return { from, options: registry.material_roles.map((r) => ({ label: r.name, type: 'property', detail: r.kind, apply: r.name + ' = ' })) };
  }
  if (!header) {
    return { from, options: ['format', 'seed', 'description'].map((k) => ({ label: k, type: 'keyword', apply: k + ' = ' })) };
  }
  return null;
}
