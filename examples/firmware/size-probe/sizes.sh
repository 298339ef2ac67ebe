#!/usr/bin/env bash
# Code size of the kernel per configuration: `.text + .rodata` of each probe minus the baseline
# probe's, on a Cortex-M4F (thumbv7em-none-eabihf; `sizes.sh thumbv6m-none-eabi` for the M0).
# Prints a Markdown table and, on the M4F (the core the budget is stated for), checks the L = 2
# micromath figure of the largest operation set (evaluate + compensated projection + rotation by
# a checked quaternion) against its budget, the issue's 2 KiB goal, and FAILS above it.
# Run from anywhere; it cds here for .cargo/config.toml.
set -euo pipefail
cd "$(dirname "$0")"
target=${1:-thumbv7em-none-eabihf}
goal=2048
budget=2048
probes=(eval eval_project eval_project_rotate)
bins=(baseline "${probes[@]}")
bin_args=()
for b in "${bins[@]}"; do bin_args+=(--bin "$b"); done

text_rodata() { size -A "$1" | awk '$1 == ".text" || $1 == ".rodata" { s += $2 } END { print s }'; }

header="| backend | L |"
for p in "${probes[@]}"; do header+=" $p |"; done
echo "$header"
printf '|---|---|%s\n' "$(printf -- '---|%.0s' "${probes[@]}")"
verdict=
goal_note=
for math in micromath libm; do
  for l in 2 4 8; do
    PROBE_L=$l cargo build -q --release --target "$target" --no-default-features \
      --features "$math" "${bin_args[@]}"
    dir=target/$target/release
    base=$(text_rodata "$dir/baseline")
    row="| $math | $l |"
    for p in "${probes[@]}"; do
      s=$(( $(text_rodata "$dir/$p") - base ))
      row+=" $s |"
      if [ "$target" = thumbv7em-none-eabihf ] && [ "$math" = micromath ] && [ "$l" = 2 ] &&
        [ "$p" = "${probes[-1]}" ]; then
        goal_note="$p at L=2 with micromath: $s B (budget $goal B: $([ "$s" -le "$goal" ] && echo met || echo MISSED))"
        [ "$s" -gt "$budget" ] && verdict="FAIL: $p at L=2 with micromath is $s B, budget $budget B"
      fi
    done
    echo "$row"
  done
done
echo "(bytes of .text + .rodata above the baseline probe: $(text_rodata target/$target/release/baseline) B; $target, opt-level s, LTO)"
[ -n "${goal_note:-}" ] && echo "$goal_note"
if [ -n "$verdict" ]; then
  echo "$verdict"
  exit 1
fi
