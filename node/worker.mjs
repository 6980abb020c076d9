// One worker thread of node/pool.mjs: loads the wasm module (pkg/) once and runs the map cells it is
// given, one at a time, each as an independent Simulation (sweep_point_params for x, then for y, as
// src/map.rs `run_cell`).
//   in : {type: 'cell', index, params, axes: [[parameter, value], [parameter, value]], chunk_steps}
//        {type: 'montecarlo', index, params, request, sample | nominal: true}   one Monte Carlo task of
//                          runMonteCarlo: wasm montecarlo_sample(params, request, sample) or
//                          montecarlo_nominal(params, request)
//        {type: 'crash'}   test-only: the next cell throws an uncaught error (the pool restarts
//                          this worker and runs the cell again)
//   out: {type: 'ready'} once; {type: 'progress', index, fraction};
//        {type: 'cell', index, cell: {x, y, result, error}, elapsed_ms}
//        {type: 'montecarlo', index, point: {sample} | {nominal} | {error}, elapsed_ms}   (a bad input
//                          is the point's typed error; a trap kills the worker: the task is re-run)
import { parentPort, workerData } from 'node:worker_threads';
import { readFile } from 'node:fs/promises';
import { pathToFileURL } from 'node:url';
import path from 'node:path';

const pkg = workerData.pkgDir;
const wasm = await import(pathToFileURL(path.join(pkg, 'geardyn.js')).href);
await wasm.default({ module_or_path: await readFile(path.join(pkg, 'geardyn_bg.wasm')) });

/** The error object a wasm function throws for a bad input ({kind, parameter, message, …}). */
const isInputError = (e) => e !== null && typeof e === 'object' && !(e instanceof Error) && typeof e.kind === 'string';

let crashNext = false;

function runCell({ index, params, axes, chunk_steps: chunk = 2000 }) {
  const [[, x], [, y]] = axes;
  let sim = null;
  try {
    let p = params;
    for (const [parameter, v] of axes) p = wasm.sweep_point_params(p, parameter, v);
    // Spectra off: no number of the report depends on them (the CLI's map computes them and does
    // not print them; tests/node/pool.test.mjs compares the two).
    p.dynamics = { ...p.dynamics, record_time_series: false, spectra: false };
    sim = new wasm.Simulation(p);
    let pr;
    do {
      pr = sim.advance(chunk);
      parentPort.postMessage({ type: 'progress', index, fraction: pr.fraction });
    } while (pr.outcome === null);
    const result = sim.finish(false);
    // As the CLI's document (src/map.rs MapCell::document, simulate --json): no spectra, no time
    // histories, no TVMS curves (finish(false) keeps each stage's contact_line_curve).
    delete result.spectra;
    delete result.time_series;
    for (const st of result.stages ?? []) delete st.contact_line_curve;
    return { x, y, result, error: null };
  } catch (e) {
    if (isInputError(e)) return { x, y, result: null, error: e };
    throw e; // a trap or a bug: the worker dies, the pool re-runs the cell on a fresh one
  } finally {
    sim?.free();
  }
}

parentPort.on('message', (msg) => {
  if (msg.type === 'crash') {
    crashNext = true;
    return;
  }
  if (msg.type === 'montecarlo') {
    if (crashNext) throw new Error('test-only crash of a Monte Carlo worker');
    const t0 = performance.now();
    let point;
    try {
      point = msg.nominal ? { nominal: wasm.montecarlo_nominal(msg.params, msg.request) } : { sample: wasm.montecarlo_sample(msg.params, msg.request, msg.sample) };
    } catch (e) {
      if (!isInputError(e)) throw e;
      point = { error: e };
    }
    parentPort.postMessage({ type: 'montecarlo', index: msg.index, point, elapsed_ms: performance.now() - t0 });
    return;
  }
  if (msg.type !== 'cell') return;
  if (crashNext) throw new Error('test-only crash of a map worker');
  const t0 = performance.now();
  const cell = runCell(msg);
  parentPort.postMessage({ type: 'cell', index: msg.index, cell, elapsed_ms: performance.now() - t0 });
});
parentPort.postMessage({ type: 'ready', version: wasm.version() });
