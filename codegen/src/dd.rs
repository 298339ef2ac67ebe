//! Double-double arithmetic (about 106 bits) for generated constants, so every literal the
//! generators print is the correctly rounded `f64` of the exact value (up to ties closer than
//! 2^-100, which do not occur in practice). Portable: Dekker's split, no FMA.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn split(a: f64) -> (f64, f64) {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let hi = t - (t - a);
    (hi, a - hi)
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Dd {
    pub const fn new(hi: f64) -> Self {
        Dd { hi, lo: 0.0 }
    }
    /// π to double-double precision.
    pub const PI: Dd = Dd {
        hi: std::f64::consts::PI,
        lo: 1.224_646_799_147_353_2e-16,
    };

    fn norm(hi: f64, lo: f64) -> Self {
        let (h, l) = two_sum(hi, lo);
        Dd { hi: h, lo: l }
    }
    pub fn from_int(n: i64) -> Self {
        let hi = n as f64;
        Dd::norm(hi, (n - hi as i64) as f64)
    }
    pub fn ratio(p: i64, q: i64) -> Self {
        Dd::from_int(p) / Dd::from_int(q)
    }
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Dd::new(0.0);
        }
        let x = self.hi.sqrt();
        // One Newton step in double-double: x + (a − x²)/(2x).
        let (p, e) = two_prod(x, x);
        let r = ((self.hi - p) - e + self.lo) / (2.0 * x);
        Dd::norm(x, r)
    }
    /// The correctly rounded `f64`.
    pub fn f64(self) -> f64 {
        self.hi + self.lo
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        Dd::norm(s, e + self.lo + o.lo)
    }
}
impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}
impl Sub for Dd {
    type Output = Dd;
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}
impl Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        Dd::norm(p, e + self.hi * o.lo + self.lo * o.hi)
    }
}
impl Div for Dd {
    type Output = Dd;
    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self - o * Dd::new(q1);
        let q2 = r.hi / o.hi;
        let r = r - o * Dd::new(q2);
        let q3 = r.hi / o.hi;
        Dd::norm(q1, q2) + Dd::new(q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn known_constants_round_correctly() {
        let y00 = (Dd::new(1.0) / (Dd::new(4.0) * Dd::PI)).sqrt();
        assert_eq!(y00.f64(), 0.282_094_791_773_878_14);
        assert_eq!(
            (Dd::new(3.0) / (Dd::new(4.0) * Dd::PI)).sqrt().f64(),
            0.488_602_511_902_919_9
        );
        assert_eq!(Dd::new(2.0).sqrt().f64(), std::f64::consts::SQRT_2);
        assert_eq!((Dd::new(1.0) / Dd::new(3.0)).f64(), 1.0 / 3.0);
    }
}
