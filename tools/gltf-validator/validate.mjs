// Validates one .gltf or .glb file with the Khronos glTF Validator and prints the report as
// JSON on stdout. External resources (the .bin buffer, images) are read from the file's
// folder. Usage: node validate.mjs FILE
import { validateBytes } from 'gltf-validator';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const file = process.argv[2];
if (!file) {
  console.error('usage: node validate.mjs FILE.gltf|FILE.glb');
  process.exit(2);
}
const dir = path.dirname(file);
const data = new Uint8Array(await readFile(file));
const report = await validateBytes(data, {
  uri: path.basename(file),
  maxIssues: 0,
  externalResourceFunction: async (uri) =>
    new Uint8Array(await readFile(path.join(dir, decodeURIComponent(uri)))),
});
process.stdout.write(JSON.stringify(report, null, 1) + '\n');
