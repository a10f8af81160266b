//! Root finding by bisection, the one way the code brackets a monotone quantity
//! (densities on an isotherm or at a tension limit, temperatures on a Hugoniot,
//! energies at a pressure, distensions, interface velocities).
//!
//! Every caller states its bracket the same way: `below(x)` holds on the `lo` side
//! of the root and fails on the `hi` side; the bracket is halved at its midpoint
//! `0.5 (lo + hi)`. The caller keeps its own stopping rule (a fixed number of
//! halvings, a width, or until the midpoint no longer separates the ends) and its
//! own choice of answer from the final bracket, because those decide the last bits
//! of results that tests and restarts compare exactly.

use std::convert::Infallible;

/// Halves `[lo, hi]` at most `steps` times, stopping before a halving once
/// `converged(lo, hi)`; returns the final bracket. `below(mid)` decides which end
/// moves to the midpoint (`lo` if it holds, else `hi`).
#[inline]
pub fn bisect(lo: f64, hi: f64, steps: usize, converged: impl Fn(f64, f64) -> bool, mut below: impl FnMut(f64) -> bool) -> (f64, f64) {
    match try_bisect::<Infallible>(lo, hi, steps, converged, |x| Ok(below(x))) {
        Ok(bracket) => bracket,
    }
}

/// As [`bisect`], for a test that can fail: the first error ends the search.
#[inline]
pub fn try_bisect<E>(
    mut lo: f64,
    mut hi: f64,
    steps: usize,
    converged: impl Fn(f64, f64) -> bool,
    mut below: impl FnMut(f64) -> Result<bool, E>,
) -> Result<(f64, f64), E> {
    for _ in 0..steps {
        if converged(lo, hi) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if below(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Stopping rule "never": the full number of halvings.
pub fn never(_: f64, _: f64) -> bool {
    false
}

/// Stopping rule "the midpoint no longer lies strictly between the ends": the
/// bracket is as narrow as floating point allows.
pub fn unseparated(lo: f64, hi: f64) -> bool {
    let mid = 0.5 * (lo + hi);
    mid <= lo || mid >= hi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_square_root_of_two_to_the_last_bit() {
        let (lo, hi) = bisect(1.0, 2.0, usize::MAX, unseparated, |x| x * x < 2.0);
        assert!(lo * lo < 2.0 && hi * hi >= 2.0);
        assert_eq!(hi, f64::from_bits(lo.to_bits() + 1), "adjacent doubles");
        assert!((lo - std::f64::consts::SQRT_2).abs() <= f64::EPSILON);
    }

    #[test]
    fn a_fixed_number_of_halvings_narrows_the_bracket_by_two_to_that_power() {
        let (lo, hi) = bisect(0.0, 1.0, 10, never, |x| x < 0.3);
        assert_eq!(hi - lo, 1.0 / 1024.0);
        assert!(lo < 0.3 && 0.3 <= hi);
    }

    #[test]
    fn a_width_rule_stops_before_the_step_limit_and_an_error_stops_at_once() {
        let mut calls = 0;
        let (lo, hi) = bisect(
            0.0,
            1.0,
            200,
            |lo, hi| hi - lo < 1e-3,
            |x| {
                calls += 1;
                x < 0.7
            },
        );
        assert_eq!(calls, 10);
        assert!(hi - lo < 1e-3 && lo < 0.7 && 0.7 <= hi);
        let r: Result<_, &str> = try_bisect(0.0, 1.0, 200, never, |x| if x < 0.4 { Err("out of range") } else { Ok(false) });
        assert_eq!(r, Err("out of range"));
    }
}
