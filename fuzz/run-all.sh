#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 60) and fails on the first finding.
# Usage: fuzz/run-all.sh [SECONDS]   (from anywhere; needs the nightly toolchain; installs
# cargo-fuzz if it is missing). Honours CARGO_TARGET_DIR.
#
# `-s none`: no AddressSanitizer. The harness has no `unsafe` and the crate five blocks: calls
# into `#[target_feature]` code that touches memory only through references
# (src/rotation/zxzxz_sse.rs, src/eval/sse.rs, src/cpu.rs) and CPUID/XGETBV, which touch none
# (src/cpu.rs), so ASan could only re-find what Rust's own
# checks (bounds, overflow: cargo-fuzz builds with debug assertions) already turn into panics;
# without it the targets ran 3–4× more inputs per second (measured: direction 51 k/s against 15 k/s, accumulator 78 k/s against 20 k/s).
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-60}
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz
targets=(direction eval rotation accumulator maps fit)
cargo +nightly fuzz build -s none
passed=0
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  echo "== fuzz $t for ${secs}s"
  if cargo +nightly fuzz run -s none "$t" -- -max_total_time="$secs" -print_final_stats=1 >"/tmp/fuzz-$t.log" 2>&1; then
    grep -E "^Done|stat::number_of_executed_units" "/tmp/fuzz-$t.log" || true
    passed=$((passed + 1))
  else
    tail -40 "/tmp/fuzz-$t.log"
    echo "fuzz: FINDING in $t (artifact under fuzz/artifacts/$t)"
    echo "fuzz: $passed passed, 1 failed"
    exit 1
  fi
done
echo "fuzz: $passed passed, 0 failed"
