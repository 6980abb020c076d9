#!/usr/bin/env bash
# Every test geardyn has: fmt, clippy (native and wasm32), cargo test, wasm-pack test --node, the wasm
# build (wasm-opt'd) and its size budget, the type-check of www/ (tsc), and the headless-Chromium page
# test. Installs what is missing first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

step() { printf '\n==== %s ====\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy (native, all targets)"
cargo clippy --all-targets -- -D warnings
step "cargo clippy (wasm32 lib)"
cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings
step "cargo test"
cargo test --all-targets 2>&1 | tee /tmp/geardyn-cargo-test.log
cargo test --doc
step "wasm-pack test --node"
wasm-pack test --node
step "release wasm build + wasm-opt (scripts/build-wasm.sh)"
bash scripts/build-wasm.sh
step "wasm size budget"
# Budget for the optimised pkg/geardyn_bg.wasm, gzip -9 (README "Speed and size"). Without wasm-opt
# the module is ~398 kB gzipped and fails here, so this also catches a build that skipped wasm-opt.
# 400,000 -> 410,000 with issue 11's contact physics (402,815 B measured; README has the breakdown).
# 410,000 -> 360,000: the wasm FFT plans built from five rustfft algorithms instead of its planner
# (402,997 -> 353,787 B measured; margin 6,213 B = 1.8 %).
# 360,000 -> 385,000 with the issue-11 page: heat-map chart kind +10.7 kB, wasm ltca() export +13.8 kB,
# flank_sketch export +2.0 kB (380,044 B measured on the merge; margin 4,956 B = 1.3 %).
# 385,000 -> 395,000 with the flank_tolerances export (ISO 1328-1 tolerances + the ChaCha8 draw of
# src/tolerance.rs and src/montecarlo.rs in the wasm): 381,897 -> 388,607 B measured (+6.7 kB; margin
# 6,393 B = 1.6 %).
# 395,000 -> 412,000 with the wasm Monte Carlo exports (montecarlo_sample/montecarlo_summary: serde of
# the draw and summary types, the LTCA/contact-map phase cache): 406,446 B measured on the merge
# (margin 5,554 B = 1.4 %). Next cut: serde_json + serde_path_to_error in the wasm (~165 kB pre-opt).
# 412,000 -> 413,000 with the page design map's exports (map_axes, map_plan, map_ste_p2p) and the
# heat map's `flagged` cells: 406,446 (main c393579) -> 412,303 B measured (+5,857 B; margin 697 B).
# 413,000 -> 482,000 with the rest of the issue-12 page (merge of mapmore, mcpage, optpage, mcspeed2):
# 476,171 B measured (1,105,397 raw; margin 5,829 B = 1.2 %); the optimiser exports alone +59 kB
# (argmin, anyhow, the evaluation glue, serde of request and report: README "Speed and size").
WASM_GZ_BUDGET=482000
wasm_raw=$(wc -c < pkg/geardyn_bg.wasm)
wasm_gz=$(gzip -9 < pkg/geardyn_bg.wasm | wc -c)
printf 'wasm size: %s bytes raw, %s bytes gzip -9 (budget %s)\n' "$wasm_raw" "$wasm_gz" "$WASM_GZ_BUDGET"
if [ "$wasm_gz" -gt "$WASM_GZ_BUDGET" ]; then
  echo "FAIL: pkg/geardyn_bg.wasm is $wasm_gz bytes gzipped, over the budget of $WASM_GZ_BUDGET" >&2
  exit 1
fi
step "type-check of the page's JavaScript (tsc --checkJs against JSDoc and pkg/geardyn.d.ts)"
# pkg/geardyn.d.ts comes from the wasm build above; tsconfig.json checks the page, tsconfig.worker.json
# the worker (its own global scope).
node_modules/.bin/tsc -p tsconfig.json
node_modules/.bin/tsc -p tsconfig.worker.json
step "Node API tests (the wasm build in Node: examples/node-beta-sweep.mjs)"
node --test tests/node/
step "wasm bench in Node (informational)"
node scripts/bench-node.mjs
if [ -f package.json ]; then
  step "browser test (headless Chromium, playwright-core)"
  npm run --silent test:browser
fi
step "all tests passed"
