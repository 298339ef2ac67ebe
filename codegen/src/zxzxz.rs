//! The fixed band matrices of the ZXZXZ rotation: `X_l = D_l(R_x(90°))` for the crate's real
//! basis, so that `D_l(R_z(α) R_y(β) R_z(γ)) = Z_l(α) · X_lᵀ · Z_l(β) · X_l · Z_l(γ)` (from
//! `R_y(β) = R_x(−90°) R_z(β) R_x(90°)` and `D_l(R_x(−90°)) = X_lᵀ`).
//!
//! `X_l` is computed in double-double by the sampling identity `D = A⁻¹ C`, `A_in = Y_ln(p_i)`,
//! `C_im = Y_lm(R_xᵀ p_i)`, at `2l+1` seeded random directions `p_i` (`R_xᵀ p = (x, z, −y)` is
//! exact), and checked there: `X Xᵀ = I` and every entry outside the parity pattern below
//! vanish to `1e-24` (double-double rounding times the set's condition number), so the printed
//! constants are the correctly rounded values and the pattern's zeros are exact.
//!
//! Pattern: `R_x(90°)` maps `(x, y, z) → (x, −z, y)`, so a basis function of `y`-parity `p_y`
//! (`+` for `m ≥ 0`, `−` for `m < 0`) and `z`-parity `p_z = (−1)^{l+|m|}` goes to functions of
//! `y`-parity `p_z` and `z`-parity `p_y`. With the class `c(m) = 2·[m < 0] + [l+|m| odd]`,
//! `X[n][m] ≠ 0` only if `c(n) = swap(c(m))`, `swap(2a + b) = 2b + a`: four dense blocks with
//! about a quarter of the entries. Stored per band: block by block for the output classes
//! `c = 0, 1, 2, 3`, each `rows × cols` row-major, rows the indices `n` of class `c` and columns
//! the indices `m` of class `swap(c)`, both ascending.

use std::fmt::Write;

use crate::dd::Dd;
use crate::rotation::{array, band_dd_at, invert_dd, lit64, Rng};

/// Bands with stored `X_l`: `2..=MAX_ZX_L` (band 1 is a permutation of the matrix).
pub const MAX_ZX_L: usize = 16;

/// The class of index `n` (`m = n − l`) of band `l`.
pub fn class(l: usize, n: usize) -> usize {
    let m = n as isize - l as isize;
    2 * usize::from(m < 0) + ((l + m.unsigned_abs()) & 1)
}

/// `2a + b → 2b + a`.
pub fn swap(c: usize) -> usize {
    ((c & 1) << 1) | (c >> 1)
}

/// Dense `X_l` (row-major) in double-double, checked as described in the module docs.
pub fn x_dense(l: usize) -> Vec<Dd> {
    let w = 2 * l + 1;
    for seed in 1..64 {
        let mut rng = Rng::new(seed ^ 0x7a78_0000 ^ ((l as u64) << 40));
        // Unit to double-double precision: the recurrence assumes x² + y² + z² = 1.
        let p: Vec<[Dd; 3]> = (0..w)
            .map(|_| {
                let d = rng.direction().map(Dd::new);
                let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                d.map(|v| v / r)
            })
            .collect();
        let inv = invert_dd(w, p.iter().flat_map(|&q| band_dd_at(l, q)).collect());
        let c: Vec<Vec<Dd>> = p
            .iter()
            .map(|q| band_dd_at(l, [q[0], q[2], -q[1]]))
            .collect();
        let mut x = vec![Dd::new(0.0); w * w];
        for n in 0..w {
            for m in 0..w {
                let mut acc = Dd::new(0.0);
                for (i, ci) in c.iter().enumerate() {
                    acc = acc + inv[n * w + i] * ci[m];
                }
                x[n * w + m] = acc;
            }
        }
        let mut ok = true;
        for n in 0..w {
            for m in 0..w {
                let mut g = Dd::new(if n == m { -1.0 } else { 0.0 });
                for k in 0..w {
                    g = g + x[n * w + k] * x[m * w + k];
                }
                let zero = class(l, n) != swap(class(l, m));
                if g.f64().abs() > 1e-24 || (zero && x[n * w + m].f64().abs() > 1e-24) {
                    ok = false;
                }
            }
        }
        if ok {
            for n in 0..w {
                for m in 0..w {
                    if class(l, n) != swap(class(l, m)) {
                        x[n * w + m] = Dd::new(0.0);
                    }
                }
            }
            return x;
        }
    }
    panic!("band {l}: no set of 63 passed the checks")
}

/// The stored entries of band `l` in block order (see the module docs).
pub fn packed(l: usize) -> Vec<f64> {
    let w = 2 * l + 1;
    let x = x_dense(l);
    let mut out = Vec::new();
    for co in 0..4 {
        for n in (0..w).filter(|&n| class(l, n) == co) {
            for m in (0..w).filter(|&m| class(l, m) == swap(co)) {
                out.push(x[n * w + m].f64());
            }
        }
    }
    out
}

/// `(row n, [(packed index, column m)])` for every row of band `l`'s blocks.
fn rows(l: usize) -> Vec<(usize, Vec<(usize, usize)>)> {
    let w = 2 * l + 1;
    let mut out = Vec::new();
    let mut k = 0;
    for co in 0..4 {
        for n in (0..w).filter(|&n| class(l, n) == co) {
            let mut terms = Vec::new();
            for m in (0..w).filter(|&m| class(l, m) == swap(co)) {
                terms.push((k, m));
                k += 1;
            }
            out.push((n, terms));
        }
    }
    out.sort_by_key(|r| r.0);
    out
}

/// Index `n` of band `l` in the split layout: `z` for `m = 0`, `p[m−1]` for `m > 0`,
/// `q[|m|−1]` for `m < 0`.
fn split(l: usize, n: usize) -> String {
    match n.cmp(&l) {
        std::cmp::Ordering::Equal => "v.z".to_string(),
        std::cmp::Ordering::Greater => format!("v.p[{}]", n - l - 1),
        std::cmp::Ordering::Less => format!("v.q[{}]", l - n - 1),
    }
}

/// The split-layout struct literal of the `2l+1` expressions `e[n]`.
fn split_literal(l: usize, e: &[String]) -> String {
    let p: Vec<String> = (1..=l)
        .map(|m| format!("            {},\n", e[l + m]))
        .collect();
    let q: Vec<String> = (1..=l)
        .map(|m| format!("            {},\n", e[l - m]))
        .collect();
    format!(
        "        Split {{\n            z: {},\n            p: [\n    {}            ],\n            q: [\n    {}            ],\n        }}\n",
        e[l],
        p.join("    "),
        q.join("    ")
    )
}

/// `XL`, the straight-line products with `X_l` and `X_lᵀ`, in the split layout.
fn products(s: &mut String, l: usize) {
    let w = 2 * l + 1;
    let rs = rows(l);
    let vals = packed(l);
    // Literal constants (`k(v)` rounds to `T`), so they fold into the code across crates; ±1
    // fold to a copy or a negation, exact zeros inside a block are left out.
    let sum = |terms: &[(usize, usize)], v: &str| {
        let mut out = String::new();
        for &(k, i) in terms {
            let c = vals[k];
            let (neg, mag) = (c < 0.0, c.abs());
            let _ = v;
            let x = split(l, i);
            let term = if mag == 1.0 {
                x
            } else if mag == 0.0 {
                continue;
            } else {
                format!("k({}) * {x}", lit64(mag))
            };
            if out.is_empty() {
                out = if neg { format!("-{term}") } else { term };
            } else {
                out = format!("{out} {} {term}", if neg { '-' } else { '+' });
            }
        }
        if out.is_empty() {
            "T::ZERO".to_string()
        } else {
            out
        }
    };
    let fwd: Vec<String> = rs.iter().map(|(_, terms)| sum(terms, "v")).collect();
    let bwd: Vec<String> = (0..w)
        .map(|m| {
            let terms: Vec<(usize, usize)> = rs
                .iter()
                .flat_map(|(n, t)| t.iter().filter(|e| e.1 == m).map(move |e| (e.0, *n)))
                .collect();
            sum(&terms, "v")
        })
        .collect();
    writeln!(
        s,
        "\n/// Band {l}: `X_{l}` and `X_{l}ᵀ` times a band vector, straight-line over the blocks.\n\
         pub(crate) struct X{l};\n\n\
         impl XMat<{l}> for X{l} {{\n    \
         #[inline(always)]\n    \
         fn x<T: Real>(v: &Split<T, {l}>) -> Split<T, {l}> {{\n        \
         let k = T::from_f64;\n{}    }}\n\n    \
         #[inline(always)]\n    \
         fn xt<T: Real>(v: &Split<T, {l}>) -> Split<T, {l}> {{\n        \
         let k = T::from_f64;\n{}    }}\n}}",
        split_literal(l, &fwd),
        split_literal(l, &bwd)
    )
    .unwrap();
}

/// The text of `src/generated/zxzxz.rs`.
pub fn source() -> String {
    let mut s = String::new();
    s.push_str(
        "// @generated by shkernel-codegen (codegen/src/zxzxz.rs): do not edit; run\n\
         // `cargo run -p shkernel-codegen` after changing the generator.\n\
         //! `X_l = D_l(R_x(90°))` for bands `2..=MAX_ZX_L`, the fixed matrices of the ZXZXZ\n\
         //! rotation: only the entries of the four parity blocks (see `rotation/zxzxz.rs`), block\n\
         //! by block, row-major; one `static` per band and precision, so that a binary links only\n\
         //! the bands and precision it uses.\n\
         #![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]\n\n\
         use crate::rotation::zxzxz::{Euler, Split, XBand, XMat};\n\
         use crate::Real;\n\n",
    );
    writeln!(
        s,
        "/// The largest band with a stored `X_l`.\npub(crate) const MAX_ZX_L: usize = {MAX_ZX_L};\n"
    )
    .unwrap();
    for l in 2..=MAX_ZX_L {
        let v = packed(l);
        for ty in ["f64", "f32"] {
            let doc = format!(
                "/// Band {l}: the {} block entries of `X_{l}` ({w}×{w}), {ty}.",
                v.len(),
                w = 2 * l + 1
            );
            array(
                &mut s,
                &doc,
                &format!("XP_{l}_{}", ty.to_uppercase()),
                ty,
                &v,
                8,
            );
        }
    }
    s.push_str(
        "\n/// Run `k.band` for every stored band `2..=min(lmax, MAX_ZX_L)`, in order, with the\n\
         /// rotation's angles and the band's products `XL`. With a constant `lmax` the untaken branches fold away, and with\n\
         /// them their tables.\n\
         #[inline(always)]\npub(crate) fn for_each_band<T: Real, K: XBand<T>>(lmax: usize, e: &Euler<T>, k: &mut K) {\n",
    );
    for l in 2..=MAX_ZX_L {
        writeln!(
            s,
            "    if lmax >= {l} {{\n        k.band::<{l}, {}, X{l}>(e);\n    }}",
            2 * l + 1
        )
        .unwrap();
    }
    s.push_str("}\n");
    s.push_str(
        "\n/// The block entries of band `l`, if stored.\n\
         pub(crate) fn table<T: Real>(l: usize) -> Option<&'static [T]> {\n    match l {\n",
    );
    for l in 2..=MAX_ZX_L {
        writeln!(s, "        {l} => Some(T::pick(&XP_{l}_F32, &XP_{l}_F64)),").unwrap();
    }
    s.push_str("        _ => None,\n    }\n}\n");
    s.push_str(
        "\n/// The `f32` block entries of band `l` in a constant context (empty if not stored): the\n\
         /// SSE kernel's lane tables (`rotation/zxzxz_sse.rs`) are built from them at compile time.\n\
         #[allow(dead_code)] // read only by the x86-64 kernel\n\
         pub(crate) const fn table_f32(l: usize) -> &'static [f32] {\n    match l {\n",
    );
    for l in 2..=MAX_ZX_L {
        writeln!(s, "        {l} => &XP_{l}_F32,").unwrap();
    }
    s.push_str("        _ => &[],\n    }\n}\n");
    for l in 2..=MAX_ZX_L {
        products(&mut s, l);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_hold_a_quarter() {
        // s₀² + s₃² + 2s₁s₂ for the class sizes: ⌈(2l+1)²/4⌉ (7 of 25 at l = 2).
        for l in 2..=6 {
            let w = 2 * l + 1;
            assert_eq!(packed(l).len(), (w * w).div_ceil(4), "l={l}");
        }
    }
}
