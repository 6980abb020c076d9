// A pool of calculation workers (www/worker.js, each with its own copy of the same wasm module) for
// sweeps and design maps: the tasks of a run are independent points ('point' jobs), handed to the
// next idle worker; each result is placed by its task index, so a run gives the same results in the
// same order — bit for bit — as on one worker (each point is a fresh Simulation of the same
// parameter set; nothing is shared between points).
//
//   const pool = new WorkerPool({size: 3});
//   const run = pool.run(tasks, {onPoint(index, point, msg), onProgress(p)});
//   run.cancel();  await run.promise  → {done, total, cancelled, failed}
//
// tasks[i] = the 'point' payload of task i ({params, axes, spectra, measures, chunk_steps}; the pool
// adds index). A task's `job` names another worker job kind that answers the same way (one 'point'
// message, then its result): 'montecarlo' (a Monte Carlo sample, www/views/studies/montecarlo.js).
// onProgress gets {done, total, fraction, running: [{index, fraction, phase}]}: fraction
// = (points done + the running points' own fractions) / total. One cancel stops every worker: the
// queue is dropped and every running point is cancelled (it stops within one chunk and posts no
// point). A worker that crashes (error event, wasm trap, hang past its timeout) is restarted by its
// CalcWorker, which sends the point again; if that fails too, the pool gives the point to a fresh
// worker once more before recording it as failed ({kind: 'WorkerCrashed', …} in its place).

import { CalcWorker } from './worker-client.js';

/** navigator.hardwareConcurrency − 1, at least 1 (the page's own thread keeps a core). */
export function defaultPoolSize() {
  const hc = typeof navigator !== 'undefined' && Number.isInteger(navigator.hardwareConcurrency) ? navigator.hardwareConcurrency : 2;
  return Math.max(1, hc - 1);
}

export const MAX_POOL_SIZE = 64;

/** Attempts of one task in the pool (each attempt includes its CalcWorker's own re-send). */
const MAX_ATTEMPTS = 2;

export class WorkerPool {
  /**
   * @param {object} [o]
   * @param {number} [o.size]  workers (default defaultPoolSize())
   * @param {() => CalcWorker} [o.spawn]  makes one worker client
   */
  constructor({ size = defaultPoolSize(), spawn = () => new CalcWorker({ timeoutMs: 60_000 }) } = {}) {
    this.spawn = spawn;
    this.workers = [];
    this.restarts = 0;
    this.active = null;
    this.resize(size);
  }

  get size() {
    return this.workers.length;
  }

  /** Grow or shrink to n workers (between runs; a running run keeps its workers until it ends). */
  resize(n) {
    const size = Math.max(1, Math.min(MAX_POOL_SIZE, Math.floor(Number(n)) || 1));
    while (this.workers.length < size) this.workers.push(this.#make());
    while (this.workers.length > size) this.workers.pop().dispose();
  }

  #make() {
    const w = this.spawn();
    const onRestart = w.onRestart;
    w.onRestart = (err, resent) => {
      this.restarts += 1;
      onRestart?.(err, resent);
    };
    return w;
  }

  /**
   * Run tasks on the pool (one run at a time: a second run while one is going throws).
   * @param {object[]} tasks
   * @param {{onPoint?: (index: number, point: any, msg: any) => void, onProgress?: (p: any) => void, kind?: string}} [h]
   *   kind: the worker job of every task ('point'; 'optimize' for the optimiser's tasks)
   * @returns {{promise: Promise<{done: number, total: number, cancelled: boolean, failed: number}>, cancel: () => void}}
   */
  run(tasks, { onPoint = () => {}, onProgress = () => {}, kind = 'point' } = {}) {
    if (this.active) throw new Error('the worker pool is already running');
    const total = tasks.length;
    const queue = tasks.map((_, i) => i);
    const attempts = new Array(total).fill(0);
    const running = new Map(); // task index → {worker, job, fraction, phase}
    const idle = [...this.workers];
    let done = 0;
    let failed = 0;
    let cancelled = false;
    let finish;
    const promise = new Promise((ok) => {
      finish = ok;
    });
    const progress = () => {
      let f = 0;
      const list = [];
      for (const [index, r] of running) {
        f += r.fraction;
        list.push({ index, fraction: r.fraction, phase: r.phase, detail: r.detail });
      }
      onProgress({ done, total, fraction: total ? (done + f) / total : 1, running: list });
    };
    const settle = () => {
      if (running.size || (queue.length && !cancelled)) return;
      this.active = null;
      finish({ done, total, cancelled, failed });
    };
    const dispatch = () => {
      while (!cancelled && queue.length && idle.length) {
        let worker = idle.pop();
        if (worker.dead) {
          // Gave up after repeated failures: replace it.
          const k = this.workers.indexOf(worker);
          worker = this.#make();
          if (k >= 0) this.workers[k] = worker;
        }
        const index = queue.shift();
        attempts[index] += 1;
        const r = { worker, job: null, fraction: 0, phase: 'start', posted: false };
        running.set(index, r);
        r.job = worker.request(tasks[index].job ?? kind, { ...tasks[index], index }, {
          onProgress: (p) => {
            if (r.posted || !Number.isFinite(p.point_fraction)) return;
            r.fraction = p.point_fraction;
            r.phase = p.phase;
            r.detail = p; // the worker's progress message (the optimiser's evaluations and best value)
            progress();
          },
          onPoint: (m) => {
            if (r.posted) return;
            r.posted = true;
            r.fraction = 0; // counted in done from now on
            done += 1;
            onPoint(index, m.point, m);
          },
        });
        r.job.promise.then(
          () => {
            running.delete(index);
            idle.push(worker);
            progress();
            dispatch();
            settle();
          },
          (err) => {
            running.delete(index);
            const kind = err?.detail?.kind;
            if (kind === 'WorkerError' || kind === 'WorkerShutdown') {
              // The point threw inside the worker (a wasm trap leaves the module unusable): a fresh
              // worker takes this one's place.
              const k = this.workers.indexOf(worker);
              worker.dispose();
              worker = this.#make();
              if (k >= 0) this.workers[k] = worker;
              this.restarts += 1;
            }
            idle.push(worker);
            if (!cancelled && !r.posted) {
              if (attempts[index] < MAX_ATTEMPTS) {
                queue.unshift(index);
              } else {
                failed += 1;
                done += 1;
                const error = { kind: err?.detail?.kind ?? 'WorkerCrashed', message: `the point failed in ${attempts[index]} workers: ${err?.message ?? err}` };
                onPoint(index, { ...pointAt(tasks[index]), result: null, error }, null);
              }
            }
            progress();
            dispatch();
            settle();
          },
        );
      }
    };
    // hard: terminate the running points' workers (fresh ones take their places) instead of asking
    // them — a task inside one long wasm call (the optimiser) cannot see a 'cancel' message.
    const cancel = ({ hard = false } = {}) => {
      if (cancelled) return;
      cancelled = true;
      queue.length = 0;
      for (const r of running.values()) {
        if (hard) r.worker.restart();
        else r.worker.cancel(r.job.id);
      }
      settle();
    };
    this.active = { cancel };
    progress();
    dispatch();
    settle();
    return { promise, cancel };
  }

  /** Cancel the running run, if any (`{hard: true}`: terminate its workers, see run()). */
  cancel(o) {
    this.active?.cancel(o);
  }

  /** Test hook: worker k crashes ('throw') or hangs ('hang') on its next job. */
  crashNext(k = 0, mode = 'throw') {
    this.workers[k % this.workers.length].crashNext(mode);
  }

  async dispose() {
    this.cancel();
    await Promise.all(this.workers.map((w) => w.dispose()));
    this.workers = [];
  }
}

/** {x} or {x, y} of a task (its axes' values). */
function pointAt(task) {
  const axes = Array.isArray(task.axes) ? task.axes : [];
  return axes.length > 1 ? { x: axes[0][1], y: axes[1][1] } : { x: axes[0]?.[1] };
}
