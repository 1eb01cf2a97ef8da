// Builds the page into dist/: the bundled, minified script (esbuild, pinned by the lock
// file), the style sheet and index.html. The output is byte-for-byte reproducible from
// package-lock.json and src/, so dist/ is committed and `cargo build` needs no Node.js;
// CI rebuilds it and checks that nothing changed.
import { build } from 'esbuild';
import { copyFile, mkdir } from 'node:fs/promises';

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
await copyFile('src/app.css', 'dist/app.css');
await copyFile('src/index.html', 'dist/index.html');
