// Builds clamber-viewer.html: page.html with the player (src/main.js) and three.js bundled by
// esbuild into one inline classic script, so the page needs no module import and no fetch
// (both are blocked on file:// pages). clamber then inlines a motion into it.
//
// Usage: node viewer/build.mjs OUT.html
import { build } from 'esbuild';
import { readFileSync, writeFileSync, renameSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.html');
  process.exit(2);
}
const result = await build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true, minify: true, format: 'iife', target: 'es2020', write: false, legalComments: 'inline',
});
const runtime = result.outputFiles[0].text;
if (/<\/script/i.test(runtime)) throw new Error('the bundle contains "</script" and cannot be inlined');
const page = readFileSync(path.join(here, 'page.html'), 'utf8');
if (!page.includes('/*CLAMBER_RUNTIME*/')) throw new Error('page.html has no runtime placeholder');
const html = page.replace('/*CLAMBER_RUNTIME*/', () => runtime);
writeFileSync(out + '.tmp', html);
renameSync(out + '.tmp', out);
