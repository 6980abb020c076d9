// issue 9: unfinished Simulations (then SimulationJob) must not leak. Before the fix, 50 jobs that were cancelled (or
// just left) without `free()` grew the wasm memory from 4 MB to 147 MB: each held its window buffers
// (~2.9 MB for the preset). Now `cancel()` and `finish()` release the run at once, `free()` releases
// the job, and a job dropped without `free()` is released by the garbage collector (wasm-bindgen's
// FinalizationRegistry). The wasm memory never shrinks, so each case checks that 50 more jobs do
// not grow it beyond a small bound once one job's worth is allocated.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import v8 from 'node:v8';
import vm from 'node:vm';
import { loadWasm } from './common.mjs';

const MB = 1024 * 1024;
// Allowed growth of the wasm memory for 50 more jobs (one job's buffers are ~2.9 MB).
const BOUND = 16 * MB;

async function load() {
  const wasm = await loadWasm();
  return { wasm, memory: (await wasm.default()).memory };
}

test('50 cancelled, finished, freed or dropped SimulationJobs keep wasm memory bounded', async () => {
  const { wasm, memory } = await load();
  const params = wasm.preset('ev-reducer');
  const bytes = () => memory.buffer.byteLength;
  const run = (f) => {
    const before = bytes();
    const kept = [];
    for (let i = 0; i < 50; i++) kept.push(f(new wasm.Simulation(params)));
    return { growth: bytes() - before, kept };
  };
  // warm up: one job's worth of buffers allocated once
  const warm = new wasm.Simulation(params);
  warm.advance(100);
  warm.free();
  const start = bytes();

  const freed = run((job) => {
    job.advance(100);
    job.free();
  });
  const cancelled = run((job) => {
    job.advance(100);
    job.cancel();
    return job; // kept alive, never freed
  });
  assert.equal(cancelled.kept[0].finish().outcome.kind, 'Cancelled');
  const finished = run((job) => {
    let pr;
    do pr = job.advance(20000); while (pr.outcome === null);
    assert.equal(job.finish().outcome.kind, 'Completed');
    return job; // kept alive, never freed
  });
  const report = {
    start_mb: start / MB,
    freed_growth_mb: freed.growth / MB,
    cancelled_unfreed_growth_mb: cancelled.growth / MB,
    finished_unfreed_growth_mb: finished.growth / MB,
  };
  for (const [k, g] of Object.entries({ freed, cancelled, finished })) {
    assert.ok(g.growth <= BOUND, `${k}: wasm memory grew ${(g.growth / MB).toFixed(1)} MB for 50 jobs`);
  }

  // Dropped without cancel or free: held until the garbage collector runs the finalizers; after
  // that, the next 50 dropped jobs reuse the freed memory.
  v8.setFlagsFromString('--expose-gc');
  const gc = vm.runInNewContext('gc');
  const collect = async () => {
    for (let i = 0; i < 5; i++) {
      gc();
      await new Promise((r) => setTimeout(r, 0));
    }
  };
  const drop = (job) => {
    job.advance(100);
  };
  const first = run(drop);
  first.kept.length = 0;
  await collect();
  const second = run(drop);
  second.kept.length = 0;
  await collect();
  report.dropped_first_50_growth_mb = first.growth / MB;
  report.dropped_after_gc_growth_mb = second.growth / MB;
  report.end_mb = bytes() / MB;
  console.log(JSON.stringify(report, (_, v) => (typeof v === 'number' ? Number(v.toFixed(1)) : v)));
  assert.ok(second.growth <= BOUND, `dropped jobs after GC grew ${(second.growth / MB).toFixed(1)} MB`);
});
