#!/usr/bin/env python3
"""Independent high-precision reference generator for shkernel.

Computes orthonormal real spherical harmonics WITHOUT the Condon-Shortley
phase (Wikipedia's real-SH table), index i = l(l+1)+m, with mpmath:

  * unnormalised associated Legendre P_l^m (no (-1)^m phase) via the classic
    recurrence in l for fixed m, starting from P_m^m = (2m-1)!! sin^m(theta),
  * sin(theta) = sqrt(x^2+y^2)/r and cos(theta) = z/r from the exact inputs
    (never sqrt(1 - z^2)),
  * cos(m phi), sin(m phi) by the exact angle-addition (Chebyshev) recurrence
    from cos(phi) = x/rho, sin(phi) = y/rho (rho = sqrt(x^2+y^2)), so that
    structural zeros (e.g. x == 0) come out exactly zero,
  * normalisation sqrt((2l+1)/(4 pi) * (l-m)!/(l+m)!) from exact integer
    factorials (times sqrt(2) for m != 0).

Every value is computed at two working precisions (60 and 120 decimal
digits); the value is accepted when both round to the same f64.  Directions
with any disagreement are recomputed at 240 and 480 digits (Ziv-style).  A
value that still disagrees at 480 digits and keeps shrinking with the
precision is an exact zero (e.g. Y_{2,0} at (1,1,1), where 3z^2 - 1 = 0)
and is stored as +0.0; anything else aborts.

The rounding mpf -> f64 is done by our own exact integer code
(round-to-nearest-even, with correct gradual underflow), because
float(mpf) in mpmath truncates (round_fast = round_down).

Self-validation (aborts on failure):
  * comparison against mpmath.spherharm for a few dozen (l, m, direction),
    l <= 20, tolerance 1e-40,
  * comparison against the hand-written closed forms for l <= 3 at every
    special point and some random directions, tolerance 1e-40,
  * Unsoeld's theorem sum_m Y_lm^2 = (2l+1)/(4 pi) for every l and every
    direction written, in mp at the 120-digit precision, tolerance 1e-50,
  * re-reading the written files and checking the header, sizes, finiteness,
    Y_00 = 0.28209479177387814 and the Unsoeld sums in f64.

Output format (little-endian, no padding), per file:
    u32 D, u32 L,
    D times: f64 x, f64 y, f64 z, then (L+1)^2 f64 values Y_i.

Usage:  python3 tests/reference/gen_reference.py [--out DIR] [--jobs N]
Deterministic: the random directions are generated from random.Random(seed)
uniforms mapped to the sphere in mpmath (no platform libm involved).
"""

import argparse
import math
import os
import random
import struct
import sys
import time
from multiprocessing import Pool

import mpmath
from mpmath import mp, mpf

# --------------------------------------------------------------------------
# configuration
# --------------------------------------------------------------------------

DPS_TIERS = (60, 120, 240, 480)     # decimal digits; first two always run
VALIDATION_TOL = mpf("1e-40")
UNSOELD_TOL = mpf("1e-50")

DATASETS = [
    # name, kind, L, number of random directions, seed
    ("eval_f64_l32", "f64", 32, 1000, 0x5348_3332),   # 'SH32'
    ("eval_f64_l64", "f64", 64, 48, 0x5348_3634),     # 'SH64'
    ("eval_f32_l4", "f32", 4, 1000, 0x5346_3034),     # 'SF04'
    ("eval_f32_l64", "f32", 64, 48, 0x5346_3634),     # 'SF64'
]
VALIDATION_SEED = 0x56414C49                          # 'VALI'

# (mantissa bits, minimum exponent of the ulp) of the IEEE binary formats
FMT = {"f64": (53, -1074, 1024), "f32": (24, -149, 128)}


# --------------------------------------------------------------------------
# exact rounding of mpf to IEEE binary formats
# --------------------------------------------------------------------------

def round_to_format(v, kind="f64"):
    """Round mpf v to nearest (ties to even) binary64/binary32, returned as a
    Python float (exactly representable in the target format).  Handles
    gradual underflow correctly; overflow raises."""
    prec, emin_ulp, emax = FMT[kind]
    sign, man, exp, bc = v._mpf_
    if not man:
        if exp:        # inf / nan encodings in mpmath have man == 0, exp != 0
            raise ValueError("non-finite value %r" % (v,))
        return 0.0
    # value = (-1)^sign * man * 2^exp, man odd, bc = bitlength(man)
    ulp = max(exp + bc - prec, emin_ulp)
    if exp >= ulp:
        q = man << (exp - ulp)
    else:
        sh = ulp - exp
        q = man >> sh
        rem = man - (q << sh)
        half = 1 << (sh - 1)
        if rem > half or (rem == half and (q & 1)):
            q += 1
    # q * 2^ulp, q <= 2^prec
    if q.bit_length() + ulp > emax:
        raise OverflowError("value %r overflows %s" % (v, kind))
    f = math.ldexp(q, ulp)   # exact: q has <= prec bits (or == 2^prec)
    return -f if sign else f


def to_f32(x):
    """Round a Python float to the nearest f32 (struct round trip)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def is_f32(x):
    return to_f32(x) == x or (x != x)


# --------------------------------------------------------------------------
# normalisation constants (exact integer factorials), cached per precision
# --------------------------------------------------------------------------

_NORM_CACHE = {}


def norm_table(L, dps):
    """K[l][m] = sqrt((2l+1)/(4pi) (l-m)!/(l+m)!) * (sqrt2 if m>0 else 1)."""
    key = (L, dps)
    t = _NORM_CACHE.get(key)
    if t is not None:
        return t
    with mp.workdps(dps + 10):
        fact = [1] * (2 * L + 2)
        for k in range(1, 2 * L + 2):
            fact[k] = fact[k - 1] * k
        inv4pi = 1 / (4 * mp.pi)
        s2 = mp.sqrt(2)
        t = []
        for l in range(L + 1):
            row = []
            for m in range(l + 1):
                num = (2 * l + 1) * fact[l - m]
                den = fact[l + m]
                k = mp.sqrt(mpf(num) / mpf(den) * inv4pi)
                if m > 0:
                    k *= s2
                row.append(k)
            t.append(row)
    _NORM_CACHE[key] = t
    return t


# --------------------------------------------------------------------------
# core evaluation
# --------------------------------------------------------------------------

def ylm_mp(x, y, z, L, dps):
    """All (L+1)^2 real SH at the direction of the (float) triple (x,y,z),
    at `dps` decimal digits.  Returns a list of mpf indexed by l(l+1)+m."""
    K = norm_table(L, dps)
    with mp.workdps(dps):
        X, Y, Z = mpf(x), mpf(y), mpf(z)       # exact (prec >= 53)
        rho2 = X * X + Y * Y
        r = mp.sqrt(rho2 + Z * Z)
        if not r:
            raise ValueError("zero vector")
        rho = mp.sqrt(rho2)
        ct = Z / r                              # cos(theta)
        st = rho / r                            # sin(theta), >= 0
        if rho:
            c1, s1 = X / rho, Y / rho
        else:                                   # on the axis: phi irrelevant
            c1, s1 = mpf(1), mpf(0)
        # cos(m phi), sin(m phi) by angle addition
        cm = [mpf(1)] * (L + 1)
        sm = [mpf(0)] * (L + 1)
        for m in range(1, L + 1):
            cm[m] = cm[m - 1] * c1 - sm[m - 1] * s1
            sm[m] = sm[m - 1] * c1 + cm[m - 1] * s1
        out = [None] * ((L + 1) ** 2)
        pmm = mpf(1)                            # P_m^m, no CS phase
        for m in range(L + 1):
            if m > 0:
                pmm = pmm * (2 * m - 1) * st
            # l = m
            p_lm2 = None
            p_lm1 = pmm
            for l in range(m, L + 1):
                if l == m:
                    p = pmm
                elif l == m + 1:
                    p = ct * (2 * m + 1) * pmm
                else:
                    p = ((2 * l - 1) * ct * p_lm1 - (l + m - 1) * p_lm2) / (l - m)
                if l > m:
                    p_lm2, p_lm1 = p_lm1, p
                kp = K[l][m] * p
                base = l * (l + 1)
                if m == 0:
                    out[base] = kp
                else:
                    out[base + m] = kp * cm[m]
                    out[base - m] = kp * sm[m]
        return out


def unsoeld_check(vals, L, dps):
    with mp.workdps(dps):
        worst = mpf(0)
        for l in range(L + 1):
            s = mp.fsum(vals[l * l + k] ** 2 for k in range(2 * l + 1))
            e = abs(s - (2 * l + 1) / (4 * mp.pi))
            if e > worst:
                worst = e
        return worst


def _same(a, b):
    """Bitwise equality of two floats (distinguishes 0.0 and -0.0)."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def _bits(vals):
    return struct.pack("<%dd" % len(vals), *vals)


def eval_direction(args):
    """Ziv-style evaluation of one direction.  Returns
    (list of f64 values, number of tiers used, number of forced zeros,
    Unsoeld error at 120 digits)."""
    x, y, z, L = args
    results = []      # per tier: list of f64 roundings
    mpvals = []
    n = (L + 1) ** 2
    for ti, dps in enumerate(DPS_TIERS):
        v = ylm_mp(x, y, z, L, dps)
        mpvals.append(v)
        results.append([round_to_format(a) for a in v])
        if ti == 0:
            continue
        if _bits(results[-2]) == _bits(results[-1]):
            break
    tiers_used = len(results)
    final = list(results[-1])
    zeros = 0
    if _bits(results[-1]) != _bits(results[-2]):
        # only possible after the last tier: resolve exact zeros
        assert tiers_used == len(DPS_TIERS)
        va, vb = mpvals[-2], mpvals[-1]
        da, db = DPS_TIERS[-2], DPS_TIERS[-1]
        for i in range(n):
            if _same(results[-1][i], results[-2][i]):
                continue
            a, b = abs(va[i]), abs(vb[i])
            # an exact zero computes as noise ~10^-dps (or as an accidental
            # exact 0): it must be exactly 0 at the lower tier or shrink by
            # (roughly) the precision ratio, and be far below unit scale
            with mp.workdps(db):
                shrinks = (not a) or b <= a * mpf(10) ** (-(db - da) // 2)
                tiny = b < mpf(10) ** (-(db // 2))
            if shrinks and tiny:
                final[i] = 0.0
                zeros += 1
            else:
                raise RuntimeError(
                    "value %d at %r did not converge: %s vs %s"
                    % (i, (x, y, z), mpmath.nstr(va[i], 30), mpmath.nstr(vb[i], 30)))
    # Unsoeld check on the 120-digit values
    err = unsoeld_check(mpvals[1], L, DPS_TIERS[1])
    if err > UNSOELD_TOL:
        raise RuntimeError("Unsoeld check failed at %r: %s" % ((x, y, z), err))
    return final, tiers_used, zeros, float(err)


# --------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------

F64_MAX = sys.float_info.max                   # 0x1.fffffffffffffp+1023
F64_TINY = 5e-324                              # 2^-1074
F32_MAX = struct.unpack("<f", bytes.fromhex("ffff7f7f"))[0]   # 0x1.fffffep+127
F32_TINY = 2.0 ** -149                         # ~1.4e-45


def _azimuth_offsets(d, a, kind):
    """(d cos a, d sin a) computed in mp and rounded to the target type."""
    with mp.workdps(40):
        ca = mp.cos(mpf(a))
        sa = mp.sin(mpf(a))
        dx = round_to_format(mpf(d) * ca, kind)
        dy = round_to_format(mpf(d) * sa, kind)
    return dx, dy


def special_points(kind):
    pts = []

    def add(label, x, y, z):
        if kind == "f32":
            x, y, z = to_f32(x), to_f32(y), to_f32(z)
        pts.append((label, float(x), float(y), float(z)))

    big = F64_MAX if kind == "f64" else F32_MAX
    tiny = F64_TINY if kind == "f64" else F32_TINY

    # 6 axes
    for lab, v in (("+x", (1, 0, 0)), ("-x", (-1, 0, 0)), ("+y", (0, 1, 0)),
                   ("-y", (0, -1, 0)), ("+z", (0, 0, 1)), ("-z", (0, 0, -1))):
        add("axis" + lab, *v)
    # 8 cube diagonals
    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                add("diag", sx, sy, sz)
    # near both poles, off-axis by d in the xy plane, two of three azimuths
    # (a = 0 means an offset in x only)
    for i, d in enumerate((1e-4, 1e-6, 1e-8, 1e-10, 1e-15, 1e-20, 1e-30)):
        for a in ((0.0, 2.2) if i % 2 == 0 else (2.2, -0.9)):
            dx, dy = _azimuth_offsets(d, a, kind)
            for sz in (1.0, -1.0):
                add("pole%+d" % int(sz), dx, dy, sz)
    # even closer to the poles (subnormal / tiny offsets)
    if kind == "f64":
        add("pole+1", 1e-100, 0.0, 1.0)
        add("pole-1", 0.0, -1e-200, -1.0)
        add("pole+1", 3e-300, 4e-300, 1.0)
        add("pole-1", tiny, tiny, -1.0)
    else:
        add("pole+1", 1e-38, 0.0, 1.0)
        add("pole-1", 0.0, -1e-42, -1.0)
        add("pole+1", 3e-39, 4e-39, 1.0)
        add("pole-1", tiny, tiny, -1.0)
    # pole approached with a non-unit z
    add("pole+1", 1e-6, 2e-6, 1e5)
    add("pole-1", -3.0, 1.0, -1e9)
    # near the equator with tiny z
    eq_z = ((1e-8, -1e-15, 1e-30, 1e-300, tiny) if kind == "f64"
            else (1e-8, -1e-15, 1e-30, 1e-40, tiny))
    for i, zz in enumerate(eq_z):
        a = (0.0, 0.7, 2.0, -2.5, 1.1)[i]
        with mp.workdps(40):
            cx = round_to_format(mp.cos(mpf(a)), kind)
            cy = round_to_format(mp.sin(mpf(a)), kind)
        add("equator", cx, cy, zz)
    add("equator", 1.0, 1.0, -1e-10)
    add("equator", -0.6, 0.8, tiny)
    # signed zeros
    add("negzero", -0.0, -0.0, 1.0)
    add("negzero", -1.0, -0.0, 0.0)
    add("negzero", -0.0, 1.0, -0.0)
    # subnormal-only components
    if kind == "f64":
        add("subnormal", tiny, 0.0, 0.0)
        add("subnormal", 0.0, -tiny, 0.0)
        add("subnormal", 0.0, 0.0, tiny)
        add("subnormal", tiny, tiny, tiny)
        add("subnormal", 1e-310, -3e-310, 2e-310)
        add("subnormal", -tiny, 1e-310, 0.0)
        add("subnormal", 2e-308, 1e-320, -3e-315)
        add("subnormal", -1e-315, -2e-315, 5e-316)
    else:
        add("subnormal", tiny, 0.0, 0.0)
        add("subnormal", 0.0, -tiny, 0.0)
        add("subnormal", 0.0, 0.0, tiny)
        add("subnormal", tiny, tiny, tiny)
        add("subnormal", 1e-40, -3e-40, 2e-40)
        add("subnormal", -tiny, 1e-40, 0.0)
        add("subnormal", 1.1e-38, 1e-44, -3e-42)
        add("subnormal", -1e-41, -2e-41, 5e-42)
    # components near the maximum
    if kind == "f64":
        add("huge", 1.7e308, 1.7e308, 1.7e308)
        add("huge", big, big, big)
        add("huge", -big, big, -big)
        add("huge", big, 0.0, 0.0)
        add("huge", 0.0, 0.0, -big)
        add("huge", 1e308, -1.5e308, 1.2e308)
        add("huge", big, big, 1.0)
    else:
        add("huge", 3.4e38, 3.4e38, 3.4e38)
        add("huge", big, big, big)
        add("huge", -big, big, -big)
        add("huge", big, 0.0, 0.0)
        add("huge", 0.0, 0.0, -big)
        add("huge", 1e38, -1.5e38, 1.2e38)
        add("huge", big, big, 1.0)
    # mixed scales
    if kind == "f64":
        add("mixed", 1e-300, 1e300, 1.0)
        add("mixed", 1e300, 1.0, 1e-300)
        add("mixed", -1e-300, -1.0, 1e300)
        add("mixed", tiny, 1.0, big)
        add("mixed", big, tiny, 1e-300)
        add("mixed", 1e-200, 1e-100, 1.0)
        add("mixed", 1e200, -1e200, 1e100)
        add("mixed", 3e-310, 1e-300, -2e-305)
    else:
        add("mixed", 1e-38, 3e38, 1.0)
        add("mixed", 3e38, 1.0, 1e-38)
        add("mixed", -1e-38, -1.0, 3e38)
        add("mixed", tiny, 1.0, big)
        add("mixed", big, tiny, 1e-38)
        add("mixed", 1e-30, 1e-15, 1.0)
        add("mixed", 1e30, -1e30, 1e15)
        add("mixed", 3e-40, 1e-38, -2e-39)
    # f32 range components in either type (between 1e-38 and 3e38)
    add("range", 1e-38, 1e-20, 1e10)
    add("range", 3e38, 1e-38, -2e20)
    add("range", -2.5e-30, 7e-31, -1.5e-30)
    add("range", 1e20, 3e20, -2e20)
    # generic / non-unit / simple exact points
    add("generic", 0.6, 0.8, 0.0)
    add("generic", 3.0, 4.0, 12.0)
    add("generic", 1.0, 2.0, 3.0)
    add("generic", -0.25, 0.5, -0.75)
    add("generic", 2.0, 0.0, 0.0)
    add("generic", 1e-5, 0.0, 0.0)

    # sanity: representable, finite, non-zero, unchanged by the rounding
    for lab, x, y, z in pts:
        for c in (x, y, z):
            assert math.isfinite(c), (lab, x, y, z)
            if kind == "f32":
                assert is_f32(c), (lab, c)
        assert (x, y, z) != (0.0, 0.0, 0.0), lab
    return pts


def random_directions(count, seed, kind):
    """Uniform on the sphere: z = 2u-1, phi = 2 pi v, computed in mp and
    rounded to f64 (then to f32 via struct for kind == 'f32')."""
    rng = random.Random(seed)
    out = []
    with mp.workdps(40):
        twopi = 2 * mp.pi
        for _ in range(count):
            u = rng.random()
            v = rng.random()
            zz = 2 * mpf(u) - 1
            ph = twopi * mpf(v)
            rr = mp.sqrt(1 - zz * zz)
            t = [round_to_format(rr * mp.cos(ph)),
                 round_to_format(rr * mp.sin(ph)),
                 round_to_format(zz)]
            if kind == "f32":
                t = [to_f32(c) for c in t]
            if t == [0.0, 0.0, 0.0]:
                continue
            out.append(tuple(t))
    return out


# --------------------------------------------------------------------------
# validation of the script itself
# --------------------------------------------------------------------------

def closed_forms(x, y, z):
    """Wikipedia's real SH (no CS phase) for l <= 3 on the unit vector."""
    pi = mp.pi
    s = mp.sqrt
    return {
        (0, 0): s(1 / pi) / 2,
        (1, -1): s(3 / (4 * pi)) * y,
        (1, 0): s(3 / (4 * pi)) * z,
        (1, 1): s(3 / (4 * pi)) * x,
        (2, -2): s(15 / pi) / 2 * x * y,
        (2, -1): s(15 / pi) / 2 * y * z,
        (2, 0): s(5 / pi) / 4 * (3 * z * z - 1),
        (2, 1): s(15 / pi) / 2 * x * z,
        (2, 2): s(15 / pi) / 4 * (x * x - y * y),
        (3, -3): s(35 / (2 * pi)) / 4 * y * (3 * x * x - y * y),
        (3, -2): s(105 / pi) / 2 * x * y * z,
        (3, -1): s(21 / (2 * pi)) / 4 * y * (5 * z * z - 1),
        (3, 0): s(7 / pi) / 4 * (5 * z ** 3 - 3 * z),
        (3, 1): s(21 / (2 * pi)) / 4 * x * (5 * z * z - 1),
        (3, 2): s(105 / pi) / 4 * (x * x - y * y) * z,
        (3, 3): s(35 / (2 * pi)) / 4 * x * (x * x - 3 * y * y),
    }


def validate(specials):
    dps = DPS_TIERS[0]
    log = []
    # (1) against mpmath.spherharm
    rng = random.Random(VALIDATION_SEED)
    dirs = random_directions(12, VALIDATION_SEED + 1, "f64")
    dirs += [(1.0, 1.0, 1.0), (1.0, 2.0, 3.0), (-0.3, 0.1, -0.9),
             (0.0, 1.0, 0.0), (1e-3, 2e-3, 1.0), (0.5, -0.5, 1e-3)]
    worst = mpf(0)
    ncmp = 0
    cases = []
    for i in range(48):
        l = rng.randint(0, 20)
        m = rng.randint(-l, l)
        d = dirs[i % len(dirs)]
        cases.append((l, m, d))
    cases += [(20, 20, dirs[0]), (20, -20, dirs[1]), (20, 0, dirs[2]),
              (19, -7, dirs[3]), (17, 13, dirs[4])]
    with mp.workdps(dps):
        for l, m, (x, y, z) in cases:
            vals = ylm_mp(x, y, z, l, dps)
            mine = vals[l * (l + 1) + m]
            X, Y, Z = mpf(x), mpf(y), mpf(z)
            rho = mp.sqrt(X * X + Y * Y)
            theta = mp.atan2(rho, Z)
            phi = mp.atan2(Y, X)
            c = mpmath.spherharm(l, abs(m), theta, phi)
            if m > 0:
                ref = mp.sqrt(2) * (-1) ** m * mp.re(c)
            elif m < 0:
                ref = mp.sqrt(2) * (-1) ** m * mp.im(c)
            else:
                ref = mp.re(c)
            e = abs(mine - ref)
            ncmp += 1
            worst = max(worst, e)
            if e > VALIDATION_TOL:
                raise SystemExit("VALIDATION FAILED vs spherharm: l=%d m=%d dir=%r "
                                 "mine=%s ref=%s" % (l, m, (x, y, z), mine, ref))
    log.append("spherharm comparison: %d cases, l<=20, max |diff| = %s"
               % (ncmp, mpmath.nstr(worst, 3)))

    # (2) closed forms l <= 3 at all special points + random directions
    pts = [(x, y, z) for _, x, y, z in specials] + random_directions(50, VALIDATION_SEED + 2, "f64")
    worst = mpf(0)
    ncmp = 0
    with mp.workdps(dps):
        for x, y, z in pts:
            vals = ylm_mp(x, y, z, 3, dps)
            X, Y, Z = mpf(x), mpf(y), mpf(z)
            r = mp.sqrt(X * X + Y * Y + Z * Z)
            cf = closed_forms(X / r, Y / r, Z / r)
            for (l, m), ref in cf.items():
                e = abs(vals[l * (l + 1) + m] - ref)
                ncmp += 1
                worst = max(worst, e)
                if e > VALIDATION_TOL:
                    raise SystemExit("VALIDATION FAILED vs closed form: l=%d m=%d dir=%r "
                                     "mine=%s ref=%s" % (l, m, (x, y, z), vals[l * (l + 1) + m], ref))
    log.append("closed forms l<=3: %d comparisons at %d directions, max |diff| = %s"
               % (ncmp, len(pts), mpmath.nstr(worst, 3)))

    # (3) the rounding routine against known values / struct
    assert round_to_format(mpf(1) / 3) == 1.0 / 3
    assert round_to_format(mpf(2) ** -1075) == 0.0                # tie -> even (0)
    assert round_to_format(mpf(2) ** -1075 * 3) == 2 * 5e-324     # tie -> even (2)
    assert round_to_format(mpf(2) ** -1075 * mpf(1.0000001)) == 5e-324
    with mp.workdps(60):
        assert round_to_format(mp.sqrt(2)) == math.sqrt(2)
        assert round_to_format(1 / mp.sqrt(4 * mp.pi)) == 0.28209479177387814
        assert round_to_format(mp.sqrt(3 / (4 * mp.pi))) == 0.4886025119029199
        assert round_to_format(-mpf(1) / 10) == -0.1
        assert round_to_format(mpf(1) / 3, "f32") == to_f32(1.0 / 3)
    log.append("rounding routine: ok")
    return log


# --------------------------------------------------------------------------
# writing and re-reading
# --------------------------------------------------------------------------

def write_dataset(path, L, triples, values):
    n = (L + 1) ** 2
    with open(path, "wb") as f:
        f.write(struct.pack("<II", len(triples), L))
        for t, v in zip(triples, values):
            assert len(v) == n
            f.write(struct.pack("<3d", *t))
            f.write(struct.pack("<%dd" % n, *v))


def write_points(path, name, kind, L, specials, nrandom, seed):
    with open(path, "w") as f:
        f.write("# %s.bin: %s inputs, L = %d\n" % (name, kind, L))
        f.write("# records 0..%d are the special points below; records %d..%d are\n"
                % (len(specials) - 1, len(specials), len(specials) + nrandom - 1))
        f.write("# %d random directions (random.Random(0x%X), see gen_reference.py)\n"
                % (nrandom, seed))
        f.write("# index label x y z   (float.hex; decimal repr after '#')\n")
        for i, (lab, x, y, z) in enumerate(specials):
            f.write("%3d %-10s %-24s %-24s %-24s # %r %r %r\n"
                    % (i, lab, x.hex(), y.hex(), z.hex(), x, y, z))


def reread_check(path, L, triples, kind):
    n = (L + 1) ** 2
    data = open(path, "rb").read()
    D, L2 = struct.unpack_from("<II", data, 0)
    assert L2 == L and D == len(triples)
    assert len(data) == 8 + D * (3 + n) * 8, (len(data), D, n)
    off = 8
    worst = 0.0
    y00 = 0.28209479177387814
    nzero = nnegzero = nsub = 0
    for d in range(D):
        t = struct.unpack_from("<3d", data, off)
        off += 24
        v = struct.unpack_from("<%dd" % n, data, off)
        off += 8 * n
        assert t == triples[d]
        if kind == "f32":
            assert all(is_f32(c) for c in t)
        assert v[0] == y00, (d, v[0])
        assert all(math.isfinite(a) for a in v)
        for a in v:
            if a == 0.0:
                nzero += 1
                if math.copysign(1.0, a) < 0:
                    nnegzero += 1
            elif abs(a) < 2.2250738585072014e-308:
                nsub += 1
        for l in range(L + 1):
            s = math.fsum(a * a for a in v[l * l:(l + 1) ** 2])
            ref = (2 * l + 1) / (4 * math.pi)
            worst = max(worst, abs(s - ref) / ref)
    assert worst < 1e-14, worst
    return D, len(data), worst, (nzero, nnegzero, nsub)


# --------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.normpath(os.path.join(here, "..", "data")))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default=None, help="comma-separated dataset names")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    t0 = time.time()
    print("mpmath %s (backend %s), tiers %s digits"
          % (mpmath.__version__, mpmath.libmp.BACKEND, DPS_TIERS))
    specials = {k: special_points(k) for k in ("f64", "f32")}
    for k in ("f64", "f32"):
        print("special points %s: %d" % (k, len(specials[k])))

    for line in validate(specials["f64"] + specials["f32"]):
        print("validation: " + line)
    print("validation done in %.1f s" % (time.time() - t0))

    wanted = set(args.only.split(",")) if args.only else None
    pool = Pool(args.jobs) if args.jobs > 1 else None
    summary = []
    for name, kind, L, nrand, seed in DATASETS:
        if wanted and name not in wanted:
            continue
        t1 = time.time()
        sp = specials[kind]
        rnd = random_directions(nrand, seed, kind)
        triples = [(x, y, z) for _, x, y, z in sp] + rnd
        work = [(x, y, z, L) for x, y, z in triples]
        if pool:
            res = pool.map(eval_direction, work, chunksize=1)
        else:
            res = list(map(eval_direction, work))
        values = [r[0] for r in res]
        tiers = [r[1] for r in res]
        zeros = sum(r[2] for r in res)
        unsoeld = max(r[3] for r in res)
        esc = [i for i, t in enumerate(tiers) if t > 2]
        path = os.path.join(args.out, name + ".bin")
        write_dataset(path, L, triples, values)
        write_points(os.path.join(args.out, name + ".points.txt"), name, kind, L,
                     sp, len(rnd), seed)
        D, size, worst, (nz, nnz, nsub) = reread_check(path, L, triples, kind)
        line = ("%s: D=%d (%d special + %d random) L=%d size=%d B; "
                "escalated dirs=%d (max tier %d digits), exact zeros forced=%d, "
                "Unsoeld mp err<=%.1e, f64 rel err<=%.1e; stored zeros=%d "
                "(of which -0.0: %d), subnormal values=%d; %.1f s"
                % (name, D, len(sp), len(rnd), L, size, len(esc),
                   DPS_TIERS[max(tiers) - 1], zeros, unsoeld, worst, nz, nnz, nsub,
                   time.time() - t1))
        if esc:
            line += "\n    escalated: " + ", ".join(
                "%s%r" % (sp[i][0] if i < len(sp) else "random", triples[i]) for i in esc[:20])
        print(line, flush=True)
        summary.append(line)
    if pool:
        pool.close()
        pool.join()
    print("total runtime %.1f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
