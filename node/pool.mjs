// Design maps and tolerance Monte Carlo in Node on a pool of worker_threads, each with its own
// instance of the same wasm module (pkg/, `scripts/build-wasm.sh`): the JS counterparts of
// `geardyn map --json` (runMap, below) and `geardyn montecarlo --json` (runMonteCarlo, at the end).
//
//   import { runMap } from './node/pool.mjs';
//   const cells = await runMap(params, 'beta_stage1_deg=9:24:1', {parameter: 'beta_stage2_deg', start: 9, end: 24, step: 1},
//                              {threads: 2, onProgress, onCell, signal});
//
// Returns `cells[]` of `{x, y, result, error}` as the CLI's `map --json` gives them: y-major (cell
// i = iy · nx + ix), `result` the simulate report (as `simulate --json`: no time histories, no TVMS
// curves, no spectra) or null, `error` the core's typed error object of an invalid design or null.
// Axis values are the CLI's (start + i · step, end inclusive within 1e-9 of a step). Each cell is an
// independent Simulation placed by its index, so the cells are identical, bit for bit, for every
// thread count. The numbers equal the native CLI's to ~1e-12 relative, not bitwise: wasm and the
// native build use different libm implementations (tests/node/pool.test.mjs measures it).
//
// Options: threads (default os.availableParallelism() − 1, at least 1); onProgress({done, total,
// fraction, running}) (fraction counts each running cell's own progress); onCell(index, cell);
// onRestart(reason) (a worker died and was replaced);
// signal (AbortSignal: every worker is stopped at once and the promise rejects with signal.reason);
// pkgDir (default ../pkg). A worker that dies (uncaught error, wasm trap, exit) is replaced and its
// cell run again (at most MAX_ATTEMPTS times, then the cell gets {kind: 'WorkerCrashed'}).
// Bad axes (unknown or overlapping parameters, empty or inverted ranges, > 10,000 cells, threads
// < 1) throw a typed error {kind: 'InvalidMap', parameter, message} before any worker starts.

import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { mapPlan, cellXY, MAX_MAP_CELLS } from '../www/map.js';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const MAX_ATTEMPTS = 3;
const MAX_AXIS_POINTS = 1000; // src/sweep.rs MAX_POINTS

export { MAX_MAP_CELLS };

/** Default thread count: the available parallelism − 1, at least 1. */
export function defaultThreads() {
  return Math.max(1, availableParallelism() - 1);
}

const mapError = (parameter, message) => ({ kind: 'InvalidMap', parameter, message });

/** An axis {parameter, values} from 'NAME=a:b:s' or {parameter, start, end, step} or {parameter, values}. */
export function axisOf(a, name) {
  let ax = a;
  if (typeof a === 'string') {
    const m = /^\s*([a-z0-9_]+)\s*=\s*([^:]+):([^:]+):([^:]+)\s*$/.exec(a);
    if (!m) throw mapError(name, `'${a}': expected NAME=start:end:step`);
    ax = { parameter: m[1], start: Number(m[2]), end: Number(m[3]), step: Number(m[4]) };
  }
  if (!ax || typeof ax !== 'object') throw mapError(name, 'expected NAME=start:end:step or {parameter, start, end, step}');
  if (Array.isArray(ax.values)) return { parameter: ax.parameter, values: ax.values };
  const { start, end, step } = ax;
  for (const [k, v] of [['start', start], ['end', end], ['step', step]]) {
    if (!Number.isFinite(v)) throw mapError(`${name}.${k}`, `${k} must be a finite number`);
  }
  if (!(step > 0)) throw mapError(`${name}.step`, `the step must be greater than 0 (got ${step})`);
  // The CLI's values (src/sweep.rs SweepRange::values): start + step · i, no rounding.
  const n = Math.floor((end - start) / step + 1e-9);
  if (n < 0) throw mapError(`${name}.end`, `the end (${end}) must not be below the start (${start})`);
  if (n + 1 > MAX_AXIS_POINTS) throw mapError(`${name}.step`, `at most ${MAX_AXIS_POINTS} points per axis`);
  return { parameter: ax.parameter, values: Array.from({ length: n + 1 }, (_, i) => start + step * i) };
}

/**
 * Run a map. See the header for the arguments and the result.
 * @param {object} params  base parameter set (e.g. preset('ev-reducer'))
 * @param {string | object} xAxis
 * @param {string | object} yAxis
 * @param {{threads?: number, onProgress?: (p: any) => void, onCell?: (i: number, cell: any) => void, onRestart?: (why: string) => void,
 *          signal?: AbortSignal, pkgDir?: string, chunkSteps?: number, _crash?: number[]}} [opts]
 *   _crash (test-only): worker slots that throw on their first cell
 * @returns {Promise<Array<{x: number, y: number, result: any, error: any}>>}
 */
export async function runMap(params, xAxis, yAxis, opts = {}) {
  const { threads = defaultThreads(), onCell = () => {}, chunkSteps = 2000 } = opts;
  if (!Number.isInteger(threads) || threads < 1) throw mapError('threads', `threads must be an integer ≥ 1 (got ${threads})`);
  const plan = mapPlan(axisOf(xAxis, 'x'), axisOf(yAxis, 'y'));
  if (plan.error) throw mapError(`${plan.error.axis}.${plan.error.field}`, plan.error.message);
  opts.signal?.throwIfAborted();
  const total = plan.x.values.length * plan.y.values.length;
  return runTasks(total, { ...opts, threads }, {
    message: (index) => {
      const { x, y } = cellXY(plan, index);
      return { type: 'cell', index, params, axes: [[plan.x.parameter, x], [plan.y.parameter, y]], chunk_steps: chunkSteps };
    },
    crashed: (index, why, n) => {
      const { x, y } = cellXY(plan, index);
      return { x, y, result: null, error: { kind: 'WorkerCrashed', parameter: 'map', message: `the cell failed in ${n} workers: ${why}` } };
    },
    onResult: onCell,
  });
}

/**
 * `total` independent tasks on a pool of worker threads (node/worker.mjs), each result placed by
 * its index: the scheduler of runMap and runMonteCarlo. `job.message(index)` is what a worker gets,
 * `job.crashed(index, why, attempts)` the result of a task that killed MAX_ATTEMPTS workers,
 * `job.onResult(index, value)` sees each result as it comes. Resolves to the results in index order.
 */
async function runTasks(total, opts, job) {
  const { threads, onProgress = () => {}, onRestart = () => {}, signal, pkgDir = path.join(HERE, '..', 'pkg'), _crash = [] } = opts;
  const results = new Array(total).fill(null);
  const queue = Array.from({ length: total }, (_, i) => i);
  const attempts = new Array(total).fill(0);
  const running = new Map(); // slot → {index, fraction}
  const slots = [];
  let done = 0;
  let stopped = false;
  let settle;
  const finished = new Promise((ok, fail) => {
    settle = { ok, fail };
  });

  const progress = () => {
    let f = 0;
    const list = [];
    for (const r of running.values()) {
      f += r.fraction;
      list.push({ index: r.index, fraction: r.fraction });
    }
    onProgress({ done, total, fraction: (done + f) / total, running: list });
  };
  const stopAll = () => {
    stopped = true;
    for (const s of slots) s.worker?.terminate();
  };
  const finishIfDone = () => {
    if (!stopped && done === total) {
      stopAll();
      settle.ok(results);
    }
  };
  const place = (index, value) => {
    results[index] = value;
    done += 1;
    job.onResult(index, value);
    progress();
    finishIfDone();
  };
  const next = (k) => {
    if (stopped) return;
    const s = slots[k];
    const index = queue.shift();
    if (index === undefined) {
      s.worker.terminate();
      s.worker = null;
      return;
    }
    attempts[index] += 1;
    running.set(k, { index, fraction: 0 });
    if (s.crash) {
      s.crash = false;
      s.worker.postMessage({ type: 'crash' });
    }
    s.worker.postMessage(job.message(index));
  };
  const spawn = (k) => {
    const w = new Worker(path.join(HERE, 'worker.mjs'), { workerData: { pkgDir } });
    const s = slots[k];
    s.worker = w;
    w.on('message', (m) => {
      if (s.worker !== w || stopped) return;
      if (m.type === 'ready') next(k);
      else if (m.type === 'progress') {
        const r = running.get(k);
        if (r && r.index === m.index) {
          r.fraction = m.fraction;
          progress();
        }
      } else if (m.type === 'cell' || m.type === 'montecarlo') {
        running.delete(k);
        place(m.index, m.type === 'cell' ? m.cell : m.point);
        next(k);
      }
    });
    const died = (why) => {
      if (s.worker !== w || stopped) return;
      s.worker = null;
      onRestart(why);
      const r = running.get(k);
      running.delete(k);
      if (r) {
        if (attempts[r.index] < MAX_ATTEMPTS) queue.unshift(r.index);
        else place(r.index, job.crashed(r.index, why, attempts[r.index]));
      }
      if (queue.length) spawn(k);
    };
    w.on('error', (e) => died(e?.message ?? String(e)));
    w.on('exit', (code) => died(`worker exited with code ${code}`));
  };
  const onAbort = () => {
    if (stopped) return;
    stopAll();
    settle.fail(signal.reason);
  };
  signal?.addEventListener('abort', onAbort, { once: true });
  const n = Math.min(threads, total);
  for (let k = 0; k < n; k++) {
    slots.push({ worker: null, crash: _crash.includes(k) });
    spawn(k);
  }
  try {
    return await finished;
  } finally {
    signal?.removeEventListener('abort', onAbort);
  }
}

// ---- tolerance Monte Carlo -------------------------------------------------------------------

/** The CLI's defaults (src/montecarlo.rs `MonteCarloRequest::default`). */
export const MC_DEFAULTS = Object.freeze({ grade: 6, samples: 200, seed: 1, bins: 20, points: null });

const cores = new Map(); // pkgDir → the wasm module on this thread (request checks, the summary)

/** The wasm module of `pkgDir` on the calling thread (loaded once). */
async function coreOf(pkgDir) {
  if (!cores.has(pkgDir)) {
    cores.set(pkgDir, (async () => {
      const wasm = await import(pathToFileURL(path.join(pkgDir, 'geardyn.js')).href);
      await wasm.default({ module_or_path: await readFile(path.join(pkgDir, 'geardyn_bg.wasm')) });
      return wasm;
    })());
  }
  return cores.get(pkgDir);
}

/**
 * A tolerance Monte Carlo on worker threads: the JS counterpart of `geardyn montecarlo --json`.
 *
 *   const doc = await runMonteCarlo(params, {grade: 6, samples: 200, seed: 1}, {threads: 2, onSample});
 *
 * `request` = MonteCarloRequest ({grade, samples, seed, bins, points}; missing fields: the CLI's
 * defaults). Every sample is one wasm `montecarlo_sample(params, request, i)` (the CLI's draws[i],
 * its own random stream), the nominal design one `montecarlo_nominal`; each is placed by its index,
 * so the document is identical, bit for bit, for every thread count. The statistics are the
 * core's `montecarlo_summary` over the samples in index order. Returns {geardyn_version, grade, seed,
 * samples, samples_ok, tolerances, nominal, stages, draws} as the CLI prints them (a failed sample
 * keeps its typed error in `draws[i].error`; a failed nominal run gives `nominal: null` and
 * `nominal_error`). The numbers equal the native CLI's to ~1e-14 relative (the draws bitwise; the
 * measures pass through wasm's libm: tests/node/pool.test.mjs).
 * Options: threads, onProgress({done, total, fraction, running}) (total = samples + 1, the
 * nominal design), onSample(index, sampleDocument), onRestart(why), signal (AbortSignal: every
 * worker stopped at once, the promise rejects with signal.reason), pkgDir.
 * Bad input (grade, samples past 10,000, bins, points, threads < 1, a gear outside the tolerance
 * formulae, an invalid parameter set) throws the core's typed error before any worker starts.
 * @param {object} params
 * @param {object} [request]
 * @param {{threads?: number, onProgress?: (p: any) => void, onSample?: (i: number, sample: any) => void, onRestart?: (why: string) => void,
 *          signal?: AbortSignal, pkgDir?: string, _crash?: number[]}} [opts]
 * @returns {Promise<any>}
 */
export async function runMonteCarlo(params, request = {}, opts = {}) {
  const { threads = defaultThreads(), onSample = () => {}, pkgDir = path.join(HERE, '..', 'pkg') } = opts;
  if (!Number.isInteger(threads) || threads < 1) {
    throw { kind: 'InvalidParameter', parameter: 'threads', message: `threads must be an integer ≥ 1 (got ${threads})` };
  }
  const core = await coreOf(pkgDir);
  const req = { ...MC_DEFAULTS, ...(request ?? {}) };
  core.montecarlo_summary(req, []); // checks the plan (grade, samples, bins, points, unknown fields): no work
  const { samples: n, seed } = req;
  // Every gear's tolerances (the validity of the formulae) and the parameter set, before any work.
  core.flank_tolerances(params, 0, 'pinion', req.grade);
  opts.signal?.throwIfAborted();
  // Task 0 = the nominal design, task k + 1 = sample k.
  const out = await runTasks(n + 1, { ...opts, threads, pkgDir }, {
    message: (index) => (index === 0 ? { type: 'montecarlo', index, params, request: req, nominal: true } : { type: 'montecarlo', index, params, request: req, sample: index - 1 }),
    crashed: (index, why, k) => {
      const error = { kind: 'WorkerCrashed', parameter: index === 0 ? 'nominal' : 'sample', message: `the ${index === 0 ? 'nominal run' : `sample ${index - 1}`} failed in ${k} workers: ${why}` };
      return index === 0 ? { error } : { sample: { index: index - 1, seed, stages: null, result: null, error } };
    },
    onResult: (index, point) => {
      if (index > 0) onSample(index - 1, point.sample ?? { index: index - 1, seed, stages: null, result: null, error: point.error });
    },
  });
  const [nominal, ...rest] = out;
  const draws = rest.map((p, i) => p.sample ?? { index: i, seed, stages: null, result: null, error: p.error });
  const summary = core.montecarlo_summary(req, draws);
  const nom = nominal.nominal ?? null;
  const nominalError = nominal.error ?? nom?.error ?? null;
  return {
    geardyn_version: core.version(),
    grade: req.grade,
    seed,
    samples: summary.samples,
    samples_ok: summary.samples_ok,
    tolerances: nom?.tolerances ?? null,
    nominal: nom?.nominal ?? null,
    ...(nominalError ? { nominal_error: nominalError } : {}),
    stages: summary.stages,
    draws,
  };
}
