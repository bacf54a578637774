//! Lane arithmetic for the batched core: `[f32; L]`, one lane per configuration, with plain
//! `a * b + c` only (no fused multiply-add, no approximate root), so every lane's result is
//! the same bit for bit whatever the SIMD width the compiler picks, and the same as a scalar
//! run. The loops over `0..L` are what the compiler vectorises.

/// Configurations per batch (and links or link pairs per step of a single configuration's check).
pub const WIDTH: usize = 8;

/// One `f32` per configuration of a batch.
pub type Lanes<const L: usize> = [f32; L];

/// `2/π` in `f32`.
const FRAC_2_PI: f32 = std::f32::consts::FRAC_2_PI;
/// `π/2` in three parts (Cody–Waite), the first two exact in few bits.
const HALF_PI_1: f32 = 1.570_312_5;
const HALF_PI_2: f32 = 4.837_513e-4;
const HALF_PI_3: f32 = 7.549_79e-8;
/// Adding and subtracting `1.5 · 2²³` rounds an `f32` below `2²²` to the nearest integer.
const ROUND: f32 = 12_582_912.0;

/// Sine and cosine of every lane (rad), about 1e-7 absolute error for `|x| < 1e4`: Cephes'
/// `sinf`/`cosf` polynomials on `[−π/4, π/4]` after reduction by `π/2`.
#[inline(always)]
pub fn sin_cos<const L: usize>(x: &Lanes<L>) -> (Lanes<L>, Lanes<L>) {
    let mut s = [0.0; L];
    let mut c = [0.0; L];
    for k in 0..L {
        let j = (x[k] * FRAC_2_PI + ROUND) - ROUND;
        let r = ((x[k] - j * HALF_PI_1) - j * HALF_PI_2) - j * HALF_PI_3;
        let z = r * r;
        let sin = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
        let cos = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
        let quadrant = (j as i32) & 3;
        let (a, b) = if quadrant & 1 == 0 { (sin, cos) } else { (cos, sin) };
        s[k] = if quadrant & 2 == 0 { a } else { -a };
        c[k] = if (quadrant + 1) & 2 == 0 { b } else { -b };
    }
    (s, c)
}

/// `a · b + c` lane by lane (two roundings).
#[inline(always)]
pub fn mul_add<const L: usize>(a: &Lanes<L>, b: f32, c: &Lanes<L>) -> Lanes<L> {
    let mut out = [0.0; L];
    for k in 0..L {
        out[k] = a[k] * b + c[k];
    }
    out
}

/// `a · b` lane by lane.
#[inline(always)]
pub fn scale<const L: usize>(a: &Lanes<L>, b: f32) -> Lanes<L> {
    let mut out = [0.0; L];
    for k in 0..L {
        out[k] = a[k] * b;
    }
    out
}

/// `a · s + b · c` lane by lane (the column mix of a turn).
#[inline(always)]
pub fn mix<const L: usize>(a: &Lanes<L>, s: &Lanes<L>, b: &Lanes<L>, c: &Lanes<L>) -> Lanes<L> {
    let mut out = [0.0; L];
    for k in 0..L {
        out[k] = a[k] * s[k] + b[k] * c[k];
    }
    out
}

/// True when some lane is set.
#[inline(always)]
pub fn any<const L: usize>(m: &[bool; L]) -> bool {
    m.iter().fold(false, |a, b| a | b)
}

/// True when some lane is at most `t`.
#[inline(always)]
pub fn any_at_most<const L: usize>(v: &Lanes<L>, t: f32) -> bool {
    v.iter().fold(false, |a, &x| a | (x <= t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_and_cosine_within_two_tenths_of_a_micro() {
        let xs: Vec<f32> = (0..20_001).map(|k| -20.0 + 0.002 * k as f32).collect();
        for x in xs.chunks_exact(8) {
            let lanes: [f32; 8] = x.try_into().expect("8 lanes");
            let (s, c) = sin_cos(&lanes);
            for k in 0..8 {
                let (ws, wc) = (lanes[k] as f64).sin_cos();
                assert!((s[k] as f64 - ws).abs() < 2e-7 && (c[k] as f64 - wc).abs() < 2e-7, "{}", lanes[k]);
                // One lane alone gives the same bits as eight together.
                let (s1, c1) = sin_cos(&[lanes[k]]);
                assert_eq!((s1[0].to_bits(), c1[0].to_bits()), (s[k].to_bits(), c[k].to_bits()));
            }
        }
    }
}
