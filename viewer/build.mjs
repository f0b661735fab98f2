// Bundles the viewer page (web/: main.js and what it imports from node_modules, style.css)
// into one IIFE script and one style sheet, inlines both into web/index.html, and writes the
// page as a C++ source (string literals of at most CHUNK bytes) for lida to embed:
//   node build.mjs OUT.cpp
// The placeholders @TITLE@, @CONFIG@ and @TRACE@ are left for the C++ side (src/page.cpp).
import {build} from 'esbuild';
import {readFileSync, writeFileSync} from 'node:fs';
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.cpp');
  process.exit(2);
}
const CHUNK = 30000;   // under the 65536 characters ISO C++ requires a compiler to take
const DELIMITER = 'lidaV';

const result = await build({
  entryPoints: [join(here, 'web', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  charset: 'ascii',
  legalComments: 'eof',
  write: false,
  outdir: join(here, 'out'),
  logLevel: 'warning',
});
let js = '', css = '';
for (const f of result.outputFiles) {
  if (f.path.endsWith('.js')) js += f.text;
  else if (f.path.endsWith('.css')) css += f.text;
}
// Inline: "</script" may close the script element early; in a JavaScript string or regular
// expression "<\/script" means the same.
js = js.replace(/<\/script/gi, '<\\/script');
if (/<\/style/i.test(css)) throw new Error('the style sheet contains "</style"');
const template = readFileSync(join(here, 'web', 'index.html'), 'utf8');
const page = template.replace('@CSS@', () => css).replace('@JS@', () => js);
for (const [what, text] of [['script', js], ['style sheet', css]]) {
  for (const p of ['@TITLE@', '@CONFIG@', '@TRACE@'])
    if (text.includes(p)) throw new Error(`the ${what} contains the placeholder ${p}`);
}
if (/[^\x00-\x7f]/.test(page)) throw new Error('the page is not ASCII (write non-ASCII text as HTML entities or \\u escapes)');
if (page.includes(')' + DELIMITER + '"')) throw new Error(`the page contains the raw string delimiter ${DELIMITER}`);

const chunks = [];
for (let i = 0; i < page.length; i += CHUNK) chunks.push(page.slice(i, i + CHUNK));
const source = `// The viewer page (viewer/web) with its scripts and styles inlined, written by
// viewer/build.mjs at build time.
#include <cstddef>
#include <string_view>

namespace lida::viewer::detail {

extern const std::string_view kPageTemplate[];
extern const std::size_t kPageTemplateParts;

const std::string_view kPageTemplate[] = {
${chunks.map((c) => `    R"${DELIMITER}(${c})${DELIMITER}"`).join(',\n')}};
const std::size_t kPageTemplateParts = ${chunks.length};

}  // namespace lida::viewer::detail
`;
writeFileSync(out, source);
console.log(`viewer page: ${page.length} bytes (script ${js.length}, style ${css.length}), ${chunks.length} parts`);
