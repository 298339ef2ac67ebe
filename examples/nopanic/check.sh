#!/usr/bin/env bash
# Proves at link time that shkernel's hot paths cannot panic (see src/main.rs), and that the
# proof is real: the same binary with one deliberately panicking call must fail to link.
#
# Usage: examples/nopanic/check.sh   (from anywhere; honours CARGO_TARGET_DIR)
#
# Each group is built alone at opt-level 3 and "s" (fat LTO, panic = "abort", one codegen
# unit) for thumbv7em-none-eabihf. A group listed in NOPANIC_KNOWN_FAILING (space-separated;
# default below) is still built and reported, but its failure does not fail the script — for a
# panic path already reported and being fixed; the script says when such a group passes again.
set -euo pipefail
cd "$(dirname "$0")"
unset RUSTFLAGS
target=thumbv7em-none-eabihf
sym=shkernel_nopanic_violation_a_panic_path_survived
# Empty: every group links (the rotation groups since their indexing was made provably in
# range). Add a group here only for a panic path already reported and being fixed.
known_failing=${NOPANIC_KNOWN_FAILING-}
rustup target add "$target" >/dev/null 2>&1 || true

passed=0
failed=0
diagnose() { # $1: features
  cargo build --profile release --target "$target" --features "diagnose,$1" >/dev/null 2>&1 || return 0
  local elf="${CARGO_TARGET_DIR:-target}/$target/release/shkernel-nopanic"
  if command -v python3 >/dev/null && command -v llvm-objdump >/dev/null; then
    echo "   functions that can still reach a panic:"
    python3 who_panics.py "$elf" | sed 's/^/     /'
  fi
}

for group in eval accumulate rotation-sampling rotation; do
  features=""
  [ "$group" = eval ] || features="$group"
  ok=1
  for profile in release release-s; do
    if ! out=$(cargo build --profile "$profile" --target "$target" --no-default-features \
        ${features:+--features "$features"} 2>&1); then
      if printf '%s\n' "$out" | grep -q "$sym"; then
        echo "panic path survived: group $group, profile $profile"
      else
        printf '%s\n' "$out" | tail -20
        echo "build error (not the panic check): group $group, profile $profile"
      fi
      ok=0
      break
    fi
  done
  if [ $ok = 1 ]; then
    echo "ok: group $group links without a panic handler (opt-level 3 and s)"
    passed=$((passed + 1))
    case " $known_failing " in *" $group "*)
      echo "   note: $group is listed in NOPANIC_KNOWN_FAILING but passes now: remove it" ;;
    esac
  else
    diagnose "$features"
    case " $known_failing " in
      *" $group "*) echo "KNOWN FAILURE (reported, not fatal): group $group" ;;
      *) failed=$((failed + 1)) ;;
    esac
  fi
done

echo "== control build with a deliberate panic: must fail to link"
if out=$(cargo build --profile release --target "$target" --features deliberate-panic 2>&1); then
  echo "FAIL: the deliberately panicking build linked, so the check proves nothing"
  failed=$((failed + 1))
elif printf '%s\n' "$out" | grep -q "$sym"; then
  echo "ok: the control build failed to link on $sym"
  passed=$((passed + 1))
else
  printf '%s\n' "$out" | tail -20
  echo "FAIL: the control build failed, but not on the panic handler's undefined symbol"
  failed=$((failed + 1))
fi
echo "nopanic: $passed passed, $failed failed"
[ "$failed" = 0 ]
