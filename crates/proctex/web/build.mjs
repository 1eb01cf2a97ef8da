// Builds the page's script into dist/app.js: the bundled, minified modules of src/ and
// CodeMirror (esbuild, pinned by the lock file). The style sheet and index.html are served
// from src/ as they are. The output is byte-for-byte reproducible from
// package-lock.json and src/, so dist/ is committed and `cargo build` needs no Node.js;
// CI rebuilds it and checks that nothing changed.
import { build } from 'esbuild';
import { mkdir } from 'node:fs/promises';

await mkdir('dist', { recursive: true });
await build({
  entryPoints: ['src/main.js'],
  bundle: true,
  minify: true,
  format: 'esm',
  target: 'es2020',
  legalComments: 'none',
  outfile: 'dist/app.js',
  logLevel: 'warning',
});
