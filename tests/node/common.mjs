// What the Node tests share: the repository root, the wasm build of pkg/ loaded into Node, the release
// CLI (`geardyn … --json`) run for its JSON, and the leaf-by-leaf comparison of a CLI report with the
// wasm one. Not a test file itself (`node --test tests/node/` runs only the *.test.mjs files).
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

export const ROOT = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const CLI = path.join(ROOT, 'target', 'release', 'geardyn');

/**
 * The wasm module of pkg/ (scripts/build-wasm.sh), initialised. Its `default()` called again returns
 * the instance's exports (the glue initialises once), e.g. `(await wasm.default()).memory`.
 */
export async function loadWasm() {
  const wasm = await import(path.join(ROOT, 'pkg', 'geardyn.js'));
  await wasm.default({ module_or_path: await readFile(path.join(ROOT, 'pkg', 'geardyn_bg.wasm')) });
  return wasm;
}

/** Build the release CLI: a no-op when it is up to date (scripts/test.sh's cargo steps build the debug one). */
export function buildCli() {
  execFileSync('cargo', ['build', '--release', '--quiet', '--bin', 'geardyn'], { cwd: ROOT, stdio: 'inherit' });
}

/** `geardyn ...args` of the release build (buildCli first), its standard output parsed as JSON. */
export function cliJson(args) {
  return JSON.parse(execFileSync(CLI, args, { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20 }));
}

/** Every leaf of `a` and `b` by path; numbers compared by relative difference. */
export function compare(a, b, where = '', out = { leaves: 0, bitwise: 0, maxRel: 0, at: '' }) {
  if (typeof a === 'number' && typeof b === 'number') {
    out.leaves += 1;
    if (Object.is(a, b)) {
      out.bitwise += 1;
    } else {
      const rel = Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
      if (rel > out.maxRel) Object.assign(out, { maxRel: rel, at: `${where}: ${a} vs ${b}` });
    }
    return out;
  }
  if (Array.isArray(a)) {
    assert.ok(Array.isArray(b) && a.length === b.length, `${where}: array lengths ${a.length} vs ${b?.length}`);
    a.forEach((v, i) => compare(v, b[i], `${where}[${i}]`, out));
    return out;
  }
  if (a && typeof a === 'object') {
    assert.deepEqual(Object.keys(b).sort(), Object.keys(a).sort(), `${where}: keys`);
    for (const k of Object.keys(a)) compare(a[k], b[k], `${where}.${k}`, out);
    return out;
  }
  assert.equal(b, a, where);
  return out;
}
