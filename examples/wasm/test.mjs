// Node 20 test of the shkernel WebAssembly module: values against the independent mpmath
// reference (tests/data/eval_f32_l4.bin, see tests/reference/README.md) and the invariants of
// projection and rotation. Exits non-zero on any failure.
//   (cd examples/wasm && cargo build --release --target wasm32-unknown-unknown)
//   node examples/wasm/test.mjs [path/to/shkernel_wasm.wasm]
import { readFile } from "node:fs/promises";

const here = new URL(".", import.meta.url);
const wasmPath = process.argv[2] ?? new URL("target/wasm32-unknown-unknown/release/shkernel_wasm.wasm", here);
const { instance } = await WebAssembly.instantiate(await readFile(wasmPath), {});
const w = instance.exports;
const N = w.sh_coeff_count();
const L = Math.round(Math.sqrt(N)) - 1;
const mem = () => new Float32Array(w.memory.buffer, w.sh_scratch(), w.sh_capacity());

let passed = 0, failed = 0;
function test(name, f) {
  let msg;
  try { msg = f(); } catch (e) { msg = String(e); }
  if (msg === true) { passed++; console.log(`test ${name} ... ok`); }
  else { failed++; console.log(`test ${name} ... FAILED\n  ${msg}`); }
}

const EPS = 2 ** -23; // f32 machine epsilon
const band = (i) => Math.floor(Math.sqrt(i));
// The crate's documented per-band error bound of the f32 basis at a normalised direction:
// ε·(l+1)²·√((2l+1)/4π) (one rounding of the input moves Y_lm by up to (l+1)²·max|Y_l|).
const bandTol = (l) => EPS * (l + 1) ** 2 * Math.sqrt((2 * l + 1) / (4 * Math.PI));

// The reference file: u32 D, u32 L, then D records of (x, y, z, (L+1)² values), all f64.
const ref = await readFile(new URL("../../tests/data/eval_f32_l4.bin", here));
const dv = new DataView(ref.buffer, ref.byteOffset, ref.byteLength);
const D = dv.getUint32(0, true), RL = dv.getUint32(4, true), RN = (RL + 1) ** 2;
const f64 = (k) => dv.getFloat64(8 + 8 * k, true);
const records = Array.from({ length: D }, (_, r) => {
  const b = r * (3 + RN);
  return { v: [f64(b), f64(b + 1), f64(b + 2)], y: Array.from({ length: N }, (_, i) => f64(b + 3 + i)) };
});

// A deterministic generator for coefficients (xorshift32), values in [−1, 1).
let seed = 0x9e3779b9;
const rand = () => { seed ^= seed << 13; seed >>>= 0; seed ^= seed >>> 17; seed ^= seed << 5; seed >>>= 0; return seed / 2 ** 31 - 1; };

test(`basis_l${L}_matches_mpmath_reference_${D}_directions`, () => {
  let worst = 0;
  for (const { v, y } of records) {
    if (w.sh_basis(v[0], v[1], v[2], 0) !== 0) return `rejected ${v}`;
    const got = mem();
    for (let i = 0; i < N; i++) {
      const e = Math.abs(got[i] - y[i]);
      worst = Math.max(worst, e / bandTol(band(i)));
      if (e > bandTol(band(i))) return `Y[${i}] at ${v}: ${got[i]} vs ${y[i]}`;
    }
  }
  console.log(`  worst error ${worst.toFixed(3)} of the band bound`);
  return true;
});

test("evaluate_matches_reference_dot_product", () => {
  for (const { v, y } of records.slice(0, 300)) {
    const c = Array.from({ length: N }, rand);
    mem().set(c, 0);
    const got = w.sh_evaluate(0, v[0], v[1], v[2]);
    const want = c.reduce((s, ci, i) => s + ci * y[i], 0);
    // Each Y_i is within its band bound; the f32 dot product of N terms adds at most
    // γ_N·Σ|c_i Y_i| with γ_N = Nε/(1 − Nε).
    const tol = c.reduce((s, ci, i) => s + Math.abs(ci) * bandTol(band(i)), 0)
      + (N * EPS / (1 - N * EPS)) * c.reduce((s, ci, i) => s + Math.abs(ci * y[i]), 0);
    if (!(Math.abs(got - want) <= tol)) return `f at ${v}: ${got} vs ${want} (tol ${tol})`;
  }
  return true;
});

test("bad_input_is_rejected", () => {
  if (w.sh_basis(0, 0, 0, 0) !== -1) return "zero vector accepted";
  if (w.sh_basis(NaN, 0, 1, 0) !== -2) return "NaN accepted";
  if (w.sh_basis(0, 0, 1, w.sh_capacity() - 1) !== -7) return "out-of-range offset accepted";
  if (!Number.isNaN(w.sh_evaluate(0, Infinity, 0, 0))) return "evaluate of ∞ not NaN";
  return true;
});

// Closed forms of the L = 2 basis (the crate's convention: no Condon–Shortley phase, index
// l(l+1)+m), in f64, written independently of the module.
const K = { c0: 0.5 / Math.sqrt(Math.PI), c1: Math.sqrt(3 / (4 * Math.PI)), c2: Math.sqrt(15 / (4 * Math.PI)),
  c20: Math.sqrt(5 / (16 * Math.PI)), c22: Math.sqrt(15 / (16 * Math.PI)) };
const basis2 = ([x, y, z]) => [K.c0, K.c1 * y, K.c1 * z, K.c1 * x, K.c2 * x * y, K.c2 * y * z,
  K.c20 * (3 * z * z - 1), K.c2 * x * z, K.c22 * (x * x - y * y)];

test("closed_forms_agree_with_reference", () => {
  // Guards the JS closed forms used below (they must match mpmath to f64 rounding).
  for (const { v, y } of records.slice(0, 200)) {
    const n = Math.hypot(...v);
    if (!(n > 1e-30 && n < 1e30)) continue;
    const b = basis2(v.map((c) => c / n));
    for (let i = 0; i < N; i++) if (Math.abs(b[i] - y[i]) > 1e-14) return `Y[${i}] at ${v}`;
  }
  return true;
});

// Product Gauss rule: 3-point Gauss–Legendre in z (exact for degree ≤ 5) × 5 uniform azimuths
// (exact for trigonometric degree ≤ 4): exact for every product of two band-≤2 functions.
const rule = [];
for (const [z, wz] of [[-Math.sqrt(0.6), 5 / 9], [0, 8 / 9], [Math.sqrt(0.6), 5 / 9]])
  for (let k = 0; k < 5; k++) {
    const p = (2 * Math.PI * k) / 5, r = Math.sqrt(1 - z * z);
    rule.push({ d: [r * Math.cos(p), r * Math.sin(p), z], w: (wz * 2 * Math.PI) / 5 });
  }

test("project_recovers_band_limited_function_exactly", () => {
  for (let trial = 0; trial < 20; trial++) {
    const c = Array.from({ length: N }, rand);
    const m = mem();
    rule.forEach(({ d, w: wk }, k) => {
      const f = basis2(d).reduce((s, y, i) => s + c[i] * y, 0);
      m.set([d[0], d[1], d[2], f, wk], 5 * k);
    });
    const out = 5 * rule.length;
    const st = w.sh_project(0, rule.length, out);
    if (st !== 0) return `status ${st}`;
    const got = mem().slice(out, out + N);
    for (let i = 0; i < N; i++) {
      // Inputs rounded to f32 (ε/2 each for value and weight; direction ε/2 per component,
      // covered by the band bound), Y_i within its band bound, compensated sum ≈ 2ε·Σ|terms|.
      let tol = 0;
      for (const { d, w: wk } of rule) {
        const b = basis2(d), f = b.reduce((s, y, j) => s + c[j] * y, 0);
        tol += wk * Math.abs(f) * (bandTol(band(i)) + 4 * EPS * Math.abs(b[i]));
      }
      if (!(Math.abs(got[i] - c[i]) <= tol)) return `a[${i}] ${got[i]} vs ${c[i]} (tol ${tol})`;
    }
  }
  return true;
});

test("project_rejects_bad_samples", () => {
  mem().set([0, 0, 0, 1, 1], 0);
  if (w.sh_project(0, 1, 100) !== -1) return "zero direction accepted";
  mem().set([0, 0, 1, 1, -1], 0);
  if (w.sh_project(0, 1, 100) !== -3) return "negative weight accepted";
  return true;
});

// Rotation by quaternion q = (w, x, y, z): R v = q v q*.
const rotateVec = ([qw, qx, qy, qz], [x, y, z]) => {
  const tx = 2 * (qy * z - qz * y), ty = 2 * (qz * x - qx * z), tz = 2 * (qx * y - qy * x);
  return [x + qw * tx + (qy * tz - qz * ty), y + qw * ty + (qz * tx - qx * tz), z + qw * tz + (qx * ty - qy * tx)];
};
const quats = [[0.9, 0.3, -0.2, 0.25], [0.1, -0.7, 0.5, 0.4], [-0.4, 0.2, 0.85, -0.3]].map((q) => {
  const n = Math.hypot(...q); return q.map((c) => Math.fround(c / n));
});
// Per-coefficient error of one rotation of band l (the firmware suite's model): stored sampling
// matrices with κ₂ ≤ 4 amplify the basis error (l+1)²ε and two dot products 2(2l+1)ε.
const rotTol = (l, norm) => 4 * ((l + 1) ** 2 + 2 * (2 * l + 1)) * EPS * norm;
const bandNorm = (a, l) => Math.hypot(...a.slice(l * l, (l + 1) ** 2));

test("rotate_preserves_band_norms_and_round_trips", () => {
  for (const q of quats) {
    const c = Array.from({ length: N }, rand);
    mem().set(c, 0);
    if (w.sh_rotate(0, q[0], q[1], q[2], q[3], 16) !== 0) return "rotation rejected";
    const g = Array.from(mem().slice(16, 16 + N));
    for (let l = 0; l <= L; l++) {
      const tol = Math.sqrt(2 * l + 1) * rotTol(l, bandNorm(c, l));
      if (!(Math.abs(bandNorm(g, l) - bandNorm(c, l)) <= tol)) return `band ${l} norm`;
    }
    if (w.sh_rotate(16, q[0], -q[1], -q[2], -q[3], 32) !== 0) return "inverse rejected";
    const back = mem().slice(32, 32 + N);
    for (let i = 0; i < N; i++)
      if (!(Math.abs(back[i] - c[i]) <= 2 * rotTol(band(i), bandNorm(c, band(i))))) return `round trip a[${i}]`;
  }
  return true;
});

test("rotated_function_takes_its_values_at_rotated_directions", () => {
  for (const q of quats) {
    const c = Array.from({ length: N }, rand);
    mem().set(c, 0);
    w.sh_rotate(0, q[0], q[1], q[2], q[3], 16);
    const g = Array.from(mem().slice(16, 16 + N));
    for (const { v } of records.slice(91, 131)) {
      const n = Math.hypot(...v), d = v.map((x) => x / n), rd = rotateVec(q, d);
      // g(R d) = f(d); both sides through the module's f32 evaluation (each within
      // Σ|a_i|·(band bound + Nε)), plus the rotation error Σ_l √(2l+1)·rotTol·√((2l+1)/4π).
      const want = basis2(d).reduce((s, y, i) => s + c[i] * y, 0);
      const got = w.sh_evaluate(16, rd[0], rd[1], rd[2]);
      let tol = 0;
      for (let i = 0; i < N; i++) tol += (Math.abs(c[i]) + Math.abs(g[i])) * (bandTol(band(i)) + N * EPS);
      for (let l = 0; l <= L; l++) tol += (2 * l + 1) * rotTol(l, bandNorm(c, l)) / Math.sqrt(4 * Math.PI);
      if (!(Math.abs(got - want) <= tol)) return `g(Rd) ${got} vs f(d) ${want} (tol ${tol})`;
    }
  }
  return true;
});

test("rotate_rejects_non_unit_quaternion", () => w.sh_rotate(0, 1.1, 0, 0, 0, 16) === -6 || "accepted |q| = 1.1");

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
