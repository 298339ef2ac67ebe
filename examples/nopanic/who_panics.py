#!/usr/bin/env python3
"""List the functions of an ELF that can reach a panic (`core::panicking::*`), with the
panic entry points each calls. Diagnosis for check.sh: run on the `diagnose` build (whose
panic handler links). Needs `nm` and `llvm-objdump`."""
import bisect
import re
import subprocess
import sys

elf = sys.argv[1]
syms = []
for line in subprocess.run(["nm", "-n", "-S", "-C", elf], capture_output=True, text=True).stdout.splitlines():
    p = line.split(None, 3)
    if len(p) == 4 and p[2] in "tT":
        syms.append((int(p[0], 16) & ~1, p[3]))
syms.sort()
addrs = [a for a, _ in syms]


def owner(a):
    i = bisect.bisect_right(addrs, a) - 1
    return syms[i][1] if i >= 0 else "?"


calls = {}
dis = subprocess.run(["llvm-objdump", "-d", "--no-show-raw-insn", elf], capture_output=True, text=True).stdout
for line in dis.splitlines():
    m = re.match(r"\s*([0-9a-f]+):\s+(bl|blx|b|b\.w|call|jmp|j\w*)\s+0x([0-9a-f]+)", line)
    if m:
        src, dst = owner(int(m.group(1), 16)), owner(int(m.group(3), 16))
        if src != dst:
            calls.setdefault(src, set()).add(dst)

panics = {s for _, s in syms if s.startswith("core::panicking::")}
reach = set(panics)
changed = True
while changed:
    changed = False
    for f, ts in calls.items():
        if f not in reach and ts & reach:
            reach.add(f)
            changed = True
if reach == panics:
    print("no function reaches a panic")
for f in sorted(reach - panics):
    if f.startswith("core::"):
        continue
    print(f"{f}  ->  {', '.join(sorted(t for t in calls.get(f, ()) if t in reach))}")
