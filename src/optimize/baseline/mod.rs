//! What the baseline optimisers (DE, GA, SA, PSO) share besides the run driver
//! ([`super::driver::Driver`]): bound handling, sampling helpers and parameter validation.

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::optimizer::Objective;

pub mod de;
pub mod ga;
pub mod sa;

/// A baseline parameter outside its valid range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value} is outside {range}")]
pub struct ParameterError {
    /// The parameter's name.
    pub name: &'static str,
    /// The rejected value.
    pub value: Real,
    /// The valid range, in words.
    pub range: &'static str,
}

/// Checks `low <= value <= high` (finite), naming the parameter when it fails.
pub fn check_range(
    name: &'static str,
    value: Real,
    low: Real,
    high: Real,
    range: &'static str,
) -> Result<Real, ParameterError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(ParameterError { name, value, range })
    }
}

/// A point drawn uniformly in the box `[lower, upper]`.
pub fn uniform_point(rng: &mut StdRng, lower: &[Real], upper: &[Real]) -> Vec<Real> {
    lower.iter().zip(upper).map(|(&lo, &hi)| lo + rng.random::<Real>() * (hi - lo)).collect()
}

/// `population` points drawn uniformly in the box.
pub fn uniform_population(rng: &mut StdRng, objective: &dyn Objective, population: usize) -> Vec<Vec<Real>> {
    (0..population).map(|_| uniform_point(rng, objective.lower(), objective.upper())).collect()
}

/// Clamps every coordinate of `x` into `[lower, upper]`.
pub fn clamp_into(x: &mut [Real], lower: &[Real], upper: &[Real]) {
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        *v = v.clamp(lo, hi);
    }
}

/// Mirrors every coordinate of `x` that left `[lower, upper]` back across the bound it crossed,
/// then clamps (for steps longer than the box).
pub fn reflect_into(x: &mut [Real], lower: &[Real], upper: &[Real]) {
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        if *v < lo {
            *v = 2.0 * lo - *v;
        } else if *v > hi {
            *v = 2.0 * hi - *v;
        }
        *v = v.clamp(lo, hi);
    }
}

/// A standard normal deviate (Box–Muller transform; one of the pair).
pub fn standard_normal(rng: &mut StdRng) -> Real {
    let u1 = 1.0 - rng.random::<Real>(); // (0, 1]
    let u2 = rng.random::<Real>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Index of the smallest value (the first one on ties); 0 for an empty slice.
pub fn argmin(values: &[Real]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if v < values[best] {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn reflect_mirrors_then_clamps() {
        let mut x = [-1.5, 2.5, 0.3, 9.0];
        reflect_into(&mut x, &[-1.0; 4], &[1.0; 4]);
        assert_eq!(x, [-0.5, -0.5, 0.3, -1.0]);
    }

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut rng = StdRng::seed_from_u64(3);
        let draws: Vec<Real> = (0..20_000).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<Real>() / draws.len() as Real;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<Real>() / draws.len() as Real;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "variance {var}");
    }

    #[test]
    fn parameters_out_of_range_are_named() {
        let err = check_range("cr", 1.5, 0.0, 1.0, "[0, 1]").unwrap_err();
        assert_eq!(err.to_string(), "cr = 1.5 is outside [0, 1]");
        assert!(check_range("cr", Real::NAN, 0.0, 1.0, "[0, 1]").is_err());
    }
}
