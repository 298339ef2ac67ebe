#!/bin/sh
# Cargo runner: run one firmware ELF on a QEMU board with semihosting; QEMU exits with the
# firmware's exit status. `-icount shift=0` makes virtual time one nanosecond per instruction,
# so SysTick counts are instruction counts, identical on every run. The timeout turns a hang
# (a fault loop, a lost exit) into a failure instead of a stuck CI job.
set -eu
board=$1
elf=$2
case $board in
  sifive_e) qemu=qemu-system-riscv32 ;;
  *) qemu=qemu-system-arm ;;
esac
exec timeout 60 "$qemu" -machine "$board" -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf"
