//! Numbers with an exponent of their own, for speed ratios through long gear trains: a
//! chain of 3,000 stages of 2:1 spreads its speeds over 2^3000, beyond f64, while every
//! element of it is an ordinary gear. Only products, quotients, sums and comparisons.

use std::cmp::Ordering;

/// `m * 2^e` with `0.5 <= |m| < 1`, or zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Wide {
    m: f64,
    e: i64,
}

impl Wide {
    pub const ZERO: Wide = Wide { m: 0.0, e: 0 };
    pub const ONE: Wide = Wide { m: 0.5, e: 1 };

    /// `None` for a number that is not finite.
    pub fn new(x: f64) -> Option<Wide> {
        x.is_finite().then(|| Wide::normal(x, 0))
    }

    fn normal(m: f64, e: i64) -> Wide {
        if m == 0.0 {
            return Wide::ZERO;
        }
        let (m, k) = frexp(m);
        Wide { m, e: e + k }
    }

    pub fn is_zero(self) -> bool {
        self.m == 0.0
    }

    pub fn is_negative(self) -> bool {
        self.m < 0.0
    }

    pub fn abs(self) -> Wide {
        Wide {
            m: self.m.abs(),
            e: self.e,
        }
    }

    pub fn neg(self) -> Wide {
        Wide {
            m: -self.m,
            e: self.e,
        }
    }

    pub fn mul(self, o: Wide) -> Wide {
        Wide::normal(self.m * o.m, self.e + o.e)
    }

    /// `self / o`; zero for a zero divisor (never asked for: pivots are non-zero).
    pub fn div(self, o: Wide) -> Wide {
        if o.is_zero() {
            return Wide::ZERO;
        }
        Wide::normal(self.m / o.m, self.e - o.e)
    }

    pub fn add(self, o: Wide) -> Wide {
        let (big, small) = if self.cmp_abs(o) == Ordering::Less {
            (o, self)
        } else {
            (self, o)
        };
        if small.is_zero() {
            return big;
        }
        let shift = big.e - small.e;
        if shift > 1100 {
            return big;
        }
        Wide::normal(big.m + small.m * 2f64.powi(-(shift as i32)), big.e)
    }

    /// Compares magnitudes.
    pub fn cmp_abs(self, o: Wide) -> Ordering {
        match (self.is_zero(), o.is_zero()) {
            (true, true) => Ordering::Equal,
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            _ => self.e.cmp(&o.e).then(self.m.abs().total_cmp(&o.m.abs())),
        }
    }

    /// The nearest f64: infinite or zero beyond its range, with the sign kept.
    pub fn to_f64(self) -> f64 {
        let e = self.e.clamp(-2000, 2000) as i32;
        // Two factors, so that neither overflows before the product does.
        self.m * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
    }
}

/// `x = m 2^e` with `0.5 <= |m| < 1`, for finite non-zero `x`.
fn frexp(x: f64) -> (f64, i64) {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    if biased == 0 {
        // Subnormal: scale into the normal range first.
        let (m, e) = frexp(x * 2f64.powi(64));
        return (m, e - 64);
    }
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, biased - 1022)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_numbers_keep_their_value_beyond_the_range_of_f64() {
        let half = Wide::new(0.5).unwrap();
        let mut x = Wide::new(1.0).unwrap();
        for _ in 0..3000 {
            x = x.mul(half);
        }
        assert!(!x.is_zero());
        assert_eq!(x.to_f64(), 0.0);
        let mut y = x;
        for _ in 0..3000 {
            y = y.div(half);
        }
        assert_eq!(y.to_f64(), 1.0);
        assert_eq!(x.add(x.neg()), Wide::ZERO);
        assert_eq!(
            Wide::new(3.0)
                .unwrap()
                .add(Wide::new(-1.0).unwrap())
                .to_f64(),
            2.0
        );
        assert_eq!(Wide::new(1e-310).unwrap().to_f64(), 1e-310);
        assert_eq!(x.cmp_abs(Wide::new(1e-300).unwrap()), Ordering::Less);
        assert_eq!(Wide::new(f64::NAN), None);
    }
}
