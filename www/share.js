// Share links: the whole input state of the page in the URL fragment.
//
// Format (version 1):   #s=1.<payload>
//   payload = base64url (RFC 4648 §5, no padding) of the UTF-8 JSON below, compressed with raw
//   DEFLATE (RFC 1951, `CompressionStream('deflate-raw')`). Browsers without CompressionStream
//   write `#s=1j.<base64url of the plain JSON>`; both are read.
//   JSON = {"p": <the full SI parameter set, as the core's `ReducerParams` (schema_version inside)>,
//           "t": <tab: "tvms" | "dynamics" | "studies" | "validation">,
//           "o": {<control id>: <value>}   chart options (checkboxes → boolean, selects → option value),
//           "pr": <preset name shown in the selector>}
//   A link is only ever read as data: at most MAX_FRAGMENT characters of fragment, at most
//   MAX_JSON bytes after decompression, JSON.parse only, then every value is checked here (shape,
//   tab and option whitelists) and the parameter values by the core (errors at their fields as for
//   typed input). Nothing from a link is inserted as HTML.

import { withAutoKeys, withFlankKeys } from './fields.js';

export const SHARE_VERSION = 1;
export const MAX_FRAGMENT = 16 * 1024;
const MAX_JSON = 256 * 1024;
export const TABS = ['tvms', 'dynamics', 'contact', 'studies', 'validation'];
/** Chart/options controls carried by a link (ids in index.html). */
export const OPTION_CONTROLS = [
  'k-from-zero', 'y-from-zero', 'time-periods', 'compliance-mode', 'compliance-stage',
  'dyn-periods', 'dyn-mean-removed', 'dyn-force-comp', 'dyn-spec-axis',
  'dyn-te-qty', 'dyn-spec-qty', 'dyn-spec-db', 'dyn-accel-axis', 'dyn-accel-db', 'dyn-accel-gear-a', 'dyn-accel-gear-b',
];

export class LinkError extends Error {}

function toBase64Url(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new LinkError('the link contains characters that are not base64url');
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  let bin;
  try {
    bin = atob(b64);
  } catch {
    throw new LinkError('the link is not valid base64url');
  }
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

async function pipe(bytes, stream, limit) {
  const reader = new Blob([bytes]).stream().pipeThrough(stream).getReader();
  const parts = [];
  let n = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    n += value.length;
    if (n > limit) {
      reader.cancel().catch(() => {});
      throw new LinkError(`the link expands to more than ${limit / 1024} KB`);
    }
    parts.push(value);
  }
  const out = new Uint8Array(n);
  let o = 0;
  for (const p of parts) {
    out.set(p, o);
    o += p.length;
  }
  return out;
}

const hasDeflate = () => typeof CompressionStream === 'function' && typeof DecompressionStream === 'function';

/** State object → fragment text (without '#'). */
export async function encodeState(state) {
  const json = new TextEncoder().encode(JSON.stringify(state));
  if (hasDeflate()) return `s=${SHARE_VERSION}.${toBase64Url(await pipe(json, new CompressionStream('deflate-raw'), Infinity))}`;
  return `s=${SHARE_VERSION}j.${toBase64Url(json)}`;
}

/** True if the fragment (location.hash) is a share link (of any version). */
export const isShareHash = (hash) => typeof hash === 'string' && hash.startsWith('#s=');

/**
 * Fragment text → raw state object ({p, t, o, pr} not yet checked). Throws LinkError with a message
 * for people (never the link's own text).
 */
export async function decodeHash(hash) {
  if (hash.length > MAX_FRAGMENT) throw new LinkError(`the link is too long (${Math.round(hash.length / 1024)} KB; at most ${MAX_FRAGMENT / 1024} KB)`);
  const body = hash.slice(3);
  const m = /^(\d{1,6})(j?)\.(.*)$/s.exec(body);
  if (!m) throw new LinkError('the link has no format version (expected “#s=1.…”)');
  const version = Number(m[1]);
  if (version !== SHARE_VERSION) {
    throw new LinkError(`the link uses format version ${version}, this page reads version ${SHARE_VERSION}${version > SHARE_VERSION ? ' (it was made by a newer geardyn)' : ''}`);
  }
  let bytes = fromBase64Url(m[3]);
  if (!m[2]) {
    if (!hasDeflate()) throw new LinkError('this browser cannot decompress the link (no DecompressionStream)');
    try {
      bytes = await pipe(bytes, new DecompressionStream('deflate-raw'), MAX_JSON);
    } catch (e) {
      if (e instanceof LinkError) throw e;
      throw new LinkError('the link is damaged (it does not decompress)');
    }
  } else if (bytes.length > MAX_JSON) {
    throw new LinkError(`the link expands to more than ${MAX_JSON / 1024} KB`);
  }
  let text;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new LinkError('the link is damaged (not UTF-8 text)');
  }
  let v;
  try {
    v = JSON.parse(text);
  } catch {
    throw new LinkError('the link is damaged (not JSON)');
  }
  if (!isPlainObject(v)) throw new LinkError('the link holds no state object');
  return v;
}

export const isPlainObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/**
 * The link's parameters laid over `base` (a preset, with its flank keys: fields.js withFlankKeys):
 * the shape (objects, the two stages, arrays; the pitch-deviation lists take the link's length)
 * comes from `base`, every leaf the link has is taken as it is (the form and the core validate it;
 * a string or NaN where a number belongs is shown at its field). Keys `base` does not know are
 * dropped. Returns {params, problems: [paths whose shape was wrong and kept from the base]}.
 */
// Lists of any length inside the parameter set (JSON paths).
const VARIABLE_LISTS = /^stages\[\d+\]\.(pinion|wheel)\.flank\.pitch_deviations_m$/;

export function overlay(base, link) {
  const problems = [];
  const walk = (b, l, path) => {
    if (Array.isArray(b)) {
      // A list whose length is the link's (pitch deviations: none or z values): its leaves as they
      // are; the core checks the count and the values.
      if (VARIABLE_LISTS.test(path) && Array.isArray(l) && l.every((v) => v === null || typeof v !== 'object')) return l.slice();
      if (!Array.isArray(l) || l.length !== b.length) {
        problems.push(path);
        return structuredClone(b);
      }
      return b.map((bi, i) => walk(bi, l[i], `${path}[${i}]`));
    }
    if (isPlainObject(b)) {
      if (!isPlainObject(l)) {
        problems.push(path);
        return structuredClone(b);
      }
      const out = {};
      for (const k of Object.keys(b)) out[k] = Object.prototype.hasOwnProperty.call(l, k) ? walk(b[k], l[k], path ? `${path}.${k}` : k) : structuredClone(b[k]);
      return out;
    }
    // A leaf: objects/arrays where a number/string belongs are the wrong shape.
    if (l !== null && typeof l === 'object') {
      problems.push(path);
      return b;
    }
    return l;
  };
  return { params: walk(base, link, ''), problems };
}

/**
 * A link's parameter set `p` laid over `preset` as the page reads it: the preset with every flank
 * and "auto" key present first (the core omits default flanks and automatic values, and overlay()
 * keeps only the keys of its base), so the link's flanks and values are read; an older link without
 * them keeps the defaults. Returns overlay()'s {params, problems}; `preset` is not changed.
 */
export function overlayOnPreset(preset, p) {
  return overlay(withFlankKeys(withAutoKeys(structuredClone(preset))), p);
}
