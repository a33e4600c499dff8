//! Two contacts at once: `f64` arithmetic in two lanes ([`F2`]), and vectors of such lanes
//! ([`V2`]).
//!
//! Each lane does exactly the IEEE operations of the scalar code it stands for, in the same
//! order and without fused multiply-adds, so a contact computed in a lane has the bits it has
//! computed alone. Written with SSE2, part of every x86-64 processor; on other targets the
//! same operations one lane after the other.

use ballast_core::Vec3;
use std::ops::{Add, Div, Mul, Sub};

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::x86_64::*;

    pub type Raw = __m128d;

    // SAFETY (every function below): SSE2 is part of the x86-64 baseline, so these
    // instructions exist on every processor this code can run on; none reads or writes
    // memory except through the references it is given.
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Raw {
        unsafe { _mm_set_pd(b, a) }
    }
    #[inline(always)]
    pub fn lanes(x: Raw) -> [f64; 2] {
        let mut out = [0.0; 2];
        unsafe { _mm_storeu_pd(out.as_mut_ptr(), x) };
        out
    }
    /// `pub fn $name(a, b) -> Raw`: one two-operand SSE2 instruction.
    macro_rules! binary {
        ($($name:ident = $instruction:ident),* $(,)?) => {$(
            #[inline(always)]
            pub fn $name(a: Raw, b: Raw) -> Raw {
                unsafe { $instruction(a, b) }
            }
        )*};
    }
    binary!(
        add = _mm_add_pd,
        sub = _mm_sub_pd,
        mul = _mm_mul_pd,
        div = _mm_div_pd,
        gt = _mm_cmpgt_pd,
        and = _mm_and_pd,
    );
    #[inline(always)]
    pub fn sqrt(a: Raw) -> Raw {
        unsafe { _mm_sqrt_pd(a) }
    }
    #[inline(always)]
    pub fn select(m: Raw, a: Raw, b: Raw) -> Raw {
        unsafe { _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)) }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    pub type Raw = [f64; 2];

    #[inline(always)]
    fn map2(a: Raw, b: Raw, f: impl Fn(f64, f64) -> f64) -> Raw {
        [f(a[0], b[0]), f(a[1], b[1])]
    }
    #[inline(always)]
    fn mask(t: bool) -> f64 {
        f64::from_bits(if t { u64::MAX } else { 0 })
    }
    pub fn new(a: f64, b: f64) -> Raw {
        [a, b]
    }
    pub fn lanes(x: Raw) -> [f64; 2] {
        x
    }
    pub fn add(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| x + y)
    }
    pub fn sub(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| x - y)
    }
    pub fn mul(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| x * y)
    }
    pub fn div(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| x / y)
    }
    pub fn sqrt(a: Raw) -> Raw {
        [a[0].sqrt(), a[1].sqrt()]
    }
    pub fn gt(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| mask(x > y))
    }
    pub fn select(m: Raw, a: Raw, b: Raw) -> Raw {
        let pick = |m: f64, a: f64, b: f64| if m.to_bits() != 0 { a } else { b };
        [pick(m[0], a[0], b[0]), pick(m[1], a[1], b[1])]
    }
    pub fn and(a: Raw, b: Raw) -> Raw {
        map2(a, b, |x, y| f64::from_bits(x.to_bits() & y.to_bits()))
    }
}

/// Two `f64`, one per lane.
#[derive(Clone, Copy)]
pub struct F2(imp::Raw);

/// Per lane, whether a comparison held.
#[derive(Clone, Copy)]
pub struct M2(imp::Raw);

impl F2 {
    /// Lane 0 `a`, lane 1 `b`.
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Self {
        F2(imp::new(a, b))
    }
    /// `x` in both lanes.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        F2(imp::new(x, x))
    }
    /// The two lanes.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 2] {
        imp::lanes(self.0)
    }
    /// Square root per lane.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F2(imp::sqrt(self.0))
    }
    /// `self > other` per lane (false where either is NaN).
    #[inline(always)]
    pub fn gt(self, other: Self) -> M2 {
        M2(imp::gt(self.0, other.0))
    }
    /// Per lane, `a` where `m` holds and `b` elsewhere.
    #[inline(always)]
    pub fn select(m: M2, a: Self, b: Self) -> Self {
        F2(imp::select(m.0, a.0, b.0))
    }
}

impl M2 {
    /// Both conditions.
    #[inline(always)]
    pub fn and(self, other: Self) -> Self {
        M2(imp::and(self.0, other.0))
    }
}

/// `impl $op for F2` by the lane function `imp::$f`.
macro_rules! lane_op {
    ($op:ident, $method:ident, $f:ident) => {
        impl $op for F2 {
            type Output = F2;
            #[inline(always)]
            fn $method(self, o: F2) -> F2 {
                F2(imp::$f(self.0, o.0))
            }
        }
    };
}
lane_op!(Add, add, add);
lane_op!(Sub, sub, sub);
lane_op!(Mul, mul, mul);
lane_op!(Div, div, div);

/// A vector per lane: `x`, `y` and `z` each hold the component of both lanes.
#[derive(Clone, Copy)]
pub struct V2 {
    /// x components.
    pub x: F2,
    /// y components.
    pub y: F2,
    /// z components.
    pub z: F2,
}

impl V2 {
    /// Lane 0 `a`, lane 1 `b`.
    #[inline(always)]
    pub fn new(a: Vec3, b: Vec3) -> Self {
        V2 {
            x: F2::new(a.x, b.x),
            y: F2::new(a.y, b.y),
            z: F2::new(a.z, b.z),
        }
    }
    /// `v` in both lanes.
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        V2::new(v, v)
    }
    /// The two vectors.
    #[inline(always)]
    pub fn lanes(self) -> [Vec3; 2] {
        let (x, y, z) = (self.x.lanes(), self.y.lanes(), self.z.lanes());
        [Vec3::new(x[0], y[0], z[0]), Vec3::new(x[1], y[1], z[1])]
    }
    /// nalgebra's `dot`: (x·x' + y·y') + z·z'.
    #[inline(always)]
    pub fn dot(self, o: V2) -> F2 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// nalgebra's `norm_squared` (its leading `0 +` changes no bit of a sum of squares).
    #[inline(always)]
    pub fn norm_squared(self) -> F2 {
        self.dot(self)
    }
    /// nalgebra's `cross`.
    #[inline(always)]
    pub fn cross(self, b: V2) -> V2 {
        V2 {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }
    /// Each component times the lane's `s`.
    #[inline(always)]
    pub fn scale(self, s: F2) -> V2 {
        V2 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    /// Each component over the lane's `s`.
    #[inline(always)]
    pub fn unscale(self, s: F2) -> V2 {
        V2 {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
    /// Per lane, `a` where `m` holds and `b` elsewhere.
    #[inline(always)]
    pub fn select(m: M2, a: V2, b: V2) -> V2 {
        V2 {
            x: F2::select(m, a.x, b.x),
            y: F2::select(m, a.y, b.y),
            z: F2::select(m, a.z, b.z),
        }
    }
}

/// `impl $op for V2`, component by component.
macro_rules! vector_op {
    ($op:ident, $method:ident) => {
        impl $op for V2 {
            type Output = V2;
            #[inline(always)]
            fn $method(self, o: V2) -> V2 {
                V2 {
                    x: self.x.$method(o.x),
                    y: self.y.$method(o.y),
                    z: self.z.$method(o.z),
                }
            }
        }
    };
}
vector_op!(Add, add);
vector_op!(Sub, sub);

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v() -> impl Strategy<Value = Vec3> {
        (-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn same(a: Vec3, b: Vec3) -> bool {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    }

    proptest! {
        /// Every lane operation gives nalgebra's bits for the vector it stands for.
        #[test]
        fn lanes_give_the_bits_of_nalgebra(a in v(), b in v(), c in v(), d in v()) {
            let (p, q) = (V2::new(a, c), V2::new(b, d));
            let dot = p.dot(q).lanes();
            prop_assert_eq!(dot[0].to_bits(), a.dot(&b).to_bits());
            prop_assert_eq!(dot[1].to_bits(), c.dot(&d).to_bits());
            let n2 = p.norm_squared().lanes();
            prop_assert_eq!(n2[0].to_bits(), a.norm_squared().to_bits());
            let [x0, x1] = p.cross(q).lanes();
            prop_assert!(same(x0, a.cross(&b)) && same(x1, c.cross(&d)));
            let s = F2::new(b.x, d.y);
            let [s0, s1] = p.scale(s).lanes();
            prop_assert!(same(s0, a * b.x) && same(s1, c * d.y));
            let [u0, u1] = p.unscale(s).lanes();
            prop_assert!(same(u0, a / b.x) && same(u1, c / d.y));
            let [e0, e1] = (p - q).lanes();
            prop_assert!(same(e0, a - b) && same(e1, c - d));
            let r = F2::new(a.x.abs(), c.x.abs()).sqrt().lanes();
            prop_assert_eq!(r[0].to_bits(), a.x.abs().sqrt().to_bits());
            prop_assert_eq!(r[1].to_bits(), c.x.abs().sqrt().to_bits());
        }
    }

    #[test]
    fn select_and_masks_pick_per_lane() {
        let (a, b) = (F2::new(1.0, 2.0), F2::new(3.0, 1.0));
        let m = a.gt(b);
        assert_eq!(F2::select(m, a, b).lanes(), [3.0, 2.0]);
        // A mask keeps or clears each lane's bits.
        let (one, zero) = (F2::splat(1.0), F2::splat(0.0));
        assert_eq!(F2::select(m.and(b.gt(a)), one, zero).lanes(), [0.0, 0.0]);
        assert_eq!(F2::select(m.and(m), one, zero).lanes(), [0.0, 1.0]);
        // NaN compares false, on either side.
        let (nan, two) = (F2::splat(f64::NAN), F2::splat(2.0));
        assert_eq!(F2::select(nan.gt(one), one, two).lanes(), [2.0, 2.0]);
        assert_eq!(F2::select(one.gt(nan), one, two).lanes(), [2.0, 2.0]);
    }
}
