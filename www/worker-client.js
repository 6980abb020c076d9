// Main-thread side of the worker protocol (documented in www/worker.js).
//
//   const calc = new CalcWorker({onFatal});
//   const job = calc.request('tvms', {params, options, with_curves: true, curve_points: 256}, {onProgress});
//   job.id;  await job.promise  → {id, kind, result, elapsed_ms, …}   (rejects on type 'error')
//   calc.request('sweep', {...}, {onProgress, onPoint})   onPoint gets each 'point' message
//   calc.cancel(job.id)
//
// Failure recovery: a worker `error` / `messageerror` event (uncaught exception, script failed to
// load) or no message at all for `timeoutMs` while a job is pending (a hang, or a worker that died
// silently) terminates the worker, starts a new one and sends every pending job again under its own
// id (once per job: a job that fails a second time is rejected); onRestart(err, resent) reports it.
// After MAX_STREAK failures without a worker getting ready in between, the pending jobs are
// rejected and onFatal is called, so the page can say so instead of waiting forever.

export class JobError extends Error {
  constructor(error) {
    super(error && error.message ? error.message : String(error));
    this.name = 'JobError';
    this.detail = error;
  }
}

const MAX_STREAK = 3;

export class CalcWorker {
  /**
   * @param {object} [o]
   * @param {(err: Error) => void} [o.onFatal]  the worker failed MAX_STREAK times in a row: given up
   * @param {(msg: object) => void} [o.onReady]
   * @param {(err: Error, resent: number) => void} [o.onRestart]  a worker died and was replaced
   * @param {number} [o.timeoutMs]
   */
  constructor({ onFatal = () => {}, onReady = () => {}, onRestart = () => {}, timeoutMs = 60_000 } = {}) {
    this.nextId = 1;
    this.pending = new Map();
    this.onFatal = onFatal;
    this.onReady = onReady;
    this.onRestart = onRestart;
    this.timeoutMs = timeoutMs;
    this.version = null;
    this.restarts = 0;
    this.streak = 0; // failures since a worker last said 'ready'
    this.dead = false;
    this.lastHeard = performance.now();
    this.#spawn();
    this.watchdog = setInterval(() => {
      if (this.pending.size && performance.now() - this.lastHeard > this.timeoutMs) {
        this.#fail({ kind: 'WorkerTimeout', message: `no reply from the calculation worker for ${Math.round(this.timeoutMs / 1000)} s` });
      }
    }, 500);
  }

  #spawn() {
    const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
    this.worker = w;
    this.lastHeard = performance.now();
    w.addEventListener('message', (ev) => {
      if (this.worker === w) this.#onMessage(ev.data);
    });
    w.addEventListener('error', (ev) => {
      ev.preventDefault();
      if (this.worker !== w) return;
      const where = ev.filename ? ` (${ev.filename.split('/').pop()}:${ev.lineno})` : '';
      this.#fail({ kind: 'WorkerCrashed', message: `calculation worker error: ${ev.message || 'script failed to load'}${where}` });
    });
    w.addEventListener('messageerror', () => {
      if (this.worker === w) this.#fail({ kind: 'WorkerMessage', message: 'calculation worker sent a message that could not be read' });
    });
  }

  /**
   * @param {string} kind
   * @param {object} [payload]
   * @param {{onProgress?: (p: any) => void, onPoint?: (m: any) => void}} [handlers]
   * @returns {{id: number, promise: Promise<any>}}
   */
  request(kind, payload = {}, { onProgress, onPoint } = {}) {
    const id = this.nextId++;
    const msg = { ...payload, id, kind };
    if (!this.pending.size) this.lastHeard = performance.now();
    const promise = new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress, onPoint, msg, retried: false });
    });
    if (this.dead) this.#fail({ kind: 'WorkerDead', message: 'the calculation worker could not be restarted' });
    else this.worker.postMessage(msg);
    return { id, promise };
  }

  cancel(id) {
    if (this.pending.has(id)) this.worker.postMessage({ id: this.nextId++, kind: 'cancel', target: id });
  }

  /**
   * Stop every pending job at once: terminate the worker (a job inside one long wasm call — the
   * optimiser — cannot see a 'cancel'), start a fresh one, reject the pending jobs with
   * {kind: 'Cancelled'}. The client stays usable (its next request goes to the fresh worker).
   */
  restart() {
    if (this.dead) return;
    this.worker.terminate();
    this.#spawn();
    const err = new JobError({ kind: 'Cancelled', message: 'cancelled: the calculation worker was stopped and restarted' });
    for (const job of this.pending.values()) job.reject(err);
    this.pending.clear();
  }

  /** Wasm linear memory and Simulation (run) counts of the worker: {wasm_memory_bytes, live_jobs, started, freed}. */
  async memory() {
    const msg = await this.request('memory').promise;
    return msg.result.ok;
  }

  /**
   * Stop for good: the worker cancels its runs, frees every Simulation ('shutdown'), closes
   * itself; terminated here after its reply or 2 s. Pending jobs are rejected (WorkerShutdown).
   */
  async dispose() {
    if (this.dead) return;
    clearInterval(this.watchdog);
    const w = this.worker;
    const reply = this.request('shutdown').promise.catch(() => null);
    const timeout = new Promise((ok) => setTimeout(ok, 2000));
    await Promise.race([reply, timeout]);
    this.dead = true;
    w.terminate();
    const err = new JobError({ kind: 'WorkerShutdown', message: 'the calculation worker was shut down' });
    for (const job of this.pending.values()) job.reject(err);
    this.pending.clear();
  }

  /** Test hook: make the worker crash (mode 'throw') or hang ('hang') on its next job. */
  crashNext(mode = 'throw') {
    this.worker.postMessage({ id: null, kind: '__test_crash_next', mode });
  }

  #onMessage(msg) {
    this.lastHeard = performance.now();
    if (!msg || typeof msg !== 'object') return;
    if (msg.id === null) {
      if (msg.type === 'ready') {
        this.version = msg.version;
        this.streak = 0;
        this.onReady(msg);
      } else if (msg.type === 'error') {
        this.#fatal(new JobError(msg.error));
      }
      return;
    }
    const job = this.pending.get(msg.id);
    if (!job) return;
    if (msg.type === 'progress') {
      if (job.onProgress) job.onProgress(msg);
      return;
    }
    if (msg.type === 'point') {
      if (job.onPoint) job.onPoint(msg);
      return;
    }
    this.pending.delete(msg.id);
    if (msg.type === 'result') job.resolve(msg);
    else job.reject(new JobError(msg.error));
  }

  /** The worker crashed, hung or died: restart it and send the pending jobs again (or give up). */
  #fail(error) {
    if (this.dead) {
      this.#fatal(new JobError(error));
      return;
    }
    this.streak += 1;
    this.worker.terminate();
    if (this.streak >= MAX_STREAK) {
      this.dead = true;
      this.#fatal(new JobError(error));
      return;
    }
    this.restarts += 1;
    this.#spawn();
    const err = new JobError(error);
    let resent = 0;
    for (const [id, job] of [...this.pending]) {
      if (job.retried) {
        this.pending.delete(id);
        job.reject(err);
        continue;
      }
      job.retried = true;
      this.worker.postMessage(job.msg);
      resent += 1;
    }
    this.onRestart(err, resent);
  }

  #fatal(err) {
    for (const job of this.pending.values()) job.reject(err);
    this.pending.clear();
    this.onFatal(err);
  }
}
