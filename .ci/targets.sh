#!/usr/bin/env bash
# Proves shkernel on its real targets: firmware checks on three emulated MCUs (QEMU), cost and
# stack on the Cortex-M4F, code-size budgets, the WASM module under Node, and the defmt build.
# Installs what it needs (idempotent), runs every step even after a failure, and exits non-zero
# if any step failed. Called by .ci/run; about 3 minutes on a 2-core machine once the targets
# and QEMU are installed (first install ≈ 40 s).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
failed=()
step() {
  local name=$1
  shift
  printf '\n== %s (%ss)\n' "$name" "$SECONDS"
  if ! "$@"; then
    echo "== FAILED: $name"
    failed+=("$name")
    return 1
  fi
}

install() {
  rustup target add thumbv7em-none-eabihf thumbv6m-none-eabi riscv32imac-unknown-none-elf \
    wasm32-unknown-unknown || return 1
  if ! command -v qemu-system-arm >/dev/null || ! command -v qemu-system-riscv32 >/dev/null; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      qemu-system-arm qemu-system-misc || return 1
  fi
  if ! command -v node >/dev/null; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      nodejs || return 1
  fi
}

# .cargo/config.toml is found from the current directory, so every firmware build cds into its
# crate; RUSTFLAGS must stay unset (it would replace the config's link arguments).
unset RUSTFLAGS

firmware() (cd examples/firmware && cargo test --release --no-fail-fast)

wasm() {
  (cd examples/wasm && cargo build --release --target wasm32-unknown-unknown) || return 1
  local m=examples/wasm/target/wasm32-unknown-unknown/release/shkernel_wasm.wasm
  local size
  size=$(wc -c <"$m")
  echo "module: $size B, gzip -9: $(gzip -9c "$m" | wc -c) B (goal ≤ 8192 B)"
  [ "$size" -le 8192 ] || echo "WARNING: the L=2 module is over its 8 KB goal"
  node examples/wasm/test.mjs "$m"
}

defmt_build() {
  CARGO_TARGET_DIR=target/defmt cargo build --target thumbv7em-none-eabihf \
    --no-default-features --features libm,micromath,defmt,bytemuck
}

# fmt and clippy of the example crates (outside the host workspace, so .ci/run's own lint
# steps do not see them).
lint() {
  local ok=0
  (cd examples/firmware && cargo fmt --check && for t in thumbv7em-none-eabihf thumbv6m-none-eabi \
    riscv32imac-unknown-none-elf; do cargo clippy -q --release --all-targets --target "$t" -- -D warnings || exit 1; done) || ok=1
  (cd examples/firmware/size-probe && cargo fmt --check &&
    cargo clippy -q --release --target thumbv7em-none-eabihf --bins -- -D warnings) || ok=1
  (cd examples/wasm && cargo fmt --check &&
    cargo clippy -q --release --target wasm32-unknown-unknown -- -D warnings) || ok=1
  return $ok
}

step "install targets, QEMU, Node" install || exit 1
step "fmt and clippy of the firmware, size-probe and wasm crates" lint
step "firmware checks and cost on mps2-an386 (M4F), microbit (M0), sifive_e (RV32)" firmware
step "code size (thumbv7em, opt-level s, LTO; budget at L=2)" examples/firmware/size-probe/sizes.sh
step "WASM module in Node" wasm
step "defmt::Format on every public type (bare-metal build)" defmt_build

printf '\n== targets done in %ss\n' "$SECONDS"
if [ ${#failed[@]} -gt 0 ]; then
  printf 'FAILED: %s\n' "${failed[@]}"
  exit 1
fi
