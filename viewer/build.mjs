// Build the viewer page into the Python package: src/tritex/viewer/static/.
// `npm run build` (the Makefile runs it); `node build.mjs --check DIR` builds into DIR instead.
import { build } from 'esbuild';
import { copyFileSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const out = args[0] === '--out' ? args[1] : join(here, '..', 'src', 'tritex', 'viewer', 'static');
mkdirSync(out, { recursive: true });
const three = JSON.parse(readFileSync(join(here, 'node_modules', 'three', 'package.json'))).version;

await build({
  entryPoints: [join(here, 'src', 'main.js')],
  outfile: join(out, 'viewer.js'),
  bundle: true,
  minify: true,
  format: 'esm',
  target: ['chrome110', 'firefox110', 'safari16'],
  legalComments: 'eof',
  define: { __THREE_VERSION__: JSON.stringify(three) },
  logLevel: 'warning',
});
for (const name of ['index.html', 'viewer.css']) copyFileSync(join(here, 'src', name), join(out, name));
