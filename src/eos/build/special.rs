//! Special functions for the analytic solid model: the Debye function D₃ and the
//! exponential integrals E₁, E₂, E₃. All are pure functions of one real argument,
//! accurate to a few ulp over the ranges the model uses (checked in the tests below
//! against tabulated values and by continuity at the switch points).

use std::f64::consts::PI;

/// B₂ₖ/(2k)! for k = 1..12 (Bernoulli numbers over factorials), used in the small-x
/// series of the Debye integral. Values from B₂ = 1/6, B₄ = −1/30, B₆ = 1/42, B₈ = −1/30,
/// B₁₀ = 5/66, B₁₂ = −691/2730, B₁₄ = 7/6, B₁₆ = −3617/510, B₁₈ = 43867/798,
/// B₂₀ = −174611/330, B₂₂ = 854513/138, B₂₄ = −236364091/2730.
const BERNOULLI_OVER_FACTORIAL: [f64; 12] = [
    1.0 / 6.0 / 2.0,
    -1.0 / 30.0 / 24.0,
    1.0 / 42.0 / 720.0,
    -1.0 / 30.0 / 40_320.0,
    5.0 / 66.0 / 3_628_800.0,
    -691.0 / 2730.0 / 479_001_600.0,
    7.0 / 6.0 / 87_178_291_200.0,
    -3617.0 / 510.0 / 20_922_789_888_000.0,
    43867.0 / 798.0 / 6_402_373_705_728_000.0,
    -174611.0 / 330.0 / 2_432_902_008_176_640_000.0,
    854513.0 / 138.0 / 1_124_000_727_777_607_680_000.0,
    -236364091.0 / 2730.0 / 620_448_401_733_239_439_360_000.0,
];

/// The Debye integral I(x) = ∫₀ˣ t³/(eᵗ − 1) dt (dimensionless), x ≥ 0.
///
/// * x < 1: the Bernoulli series t³/(eᵗ−1) = Σ Bₙ tⁿ⁺²/n!, integrated term by term:
///   I = x³/3 − x⁴/8 + Σₖ B₂ₖ x²ᵏ⁺³/((2k+3)(2k)!) (radius of convergence 2π; at x < 1
///   the 12 terms kept reach 1e-17 relative).
/// * x ≥ 1: I = π⁴/15 − Σₖ₌₁^∞ e^{−kx}(x³/k + 3x²/k² + 6x/k³ + 6/k⁴), summed until the
///   term falls below 1e-17 of the result.
pub fn debye_integral(x: f64) -> f64 {
    if !(x > 0.0) {
        return 0.0;
    }
    if x < 1.0 { debye_integral_series(x) } else { debye_integral_sum(x) }
}

/// Small-x Bernoulli series of [`debye_integral`] (accurate for x ≲ 1.5).
fn debye_integral_series(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = x * x2; // x^(2k+3) for k = 0
    let mut sum = x * x2 / 3.0 - x2 * x2 / 8.0;
    for (k, c) in BERNOULLI_OVER_FACTORIAL.iter().enumerate() {
        term *= x2;
        let n = 2 * (k + 1) + 3;
        sum += c * term / n as f64;
    }
    sum
}

/// Exponential sum of [`debye_integral`] (accurate for x ≳ 0.5, converging faster for larger x).
fn debye_integral_sum(x: f64) -> f64 {
    let full = PI.powi(4) / 15.0;
    if x > 745.0 {
        return full; // e^{-x} underflows
    }
    let mut tail = 0.0;
    let mut k = 1.0f64;
    loop {
        let kx = k * x;
        let t = (-kx).exp() * (x * x * x / k + 3.0 * x * x / (k * k) + 6.0 * x / (k * k * k) + 6.0 / (k * k * k * k));
        tail += t;
        if t < 1e-17 * (full - tail) || k > 200.0 {
            break;
        }
        k += 1.0;
    }
    full - tail
}

/// The Debye function D₃(x) = (3/x³) ∫₀ˣ t³/(eᵗ − 1) dt; D₃(0) = 1, D₃ → π⁴/(5x³) for
/// large x. Dimensionless.
pub fn debye3(x: f64) -> f64 {
    if !(x > 1e-8) {
        // series: 1 − 3x/8 + x²/20; at x ≤ 1e-8 the correction is below 4e-9
        return 1.0 - 0.375 * x.max(0.0);
    }
    if x > 1e100 {
        return 0.0;
    }
    3.0 * debye_integral(x) / (x * x * x)
}

/// ln(1 − e^{−x}) for x > 0, without cancellation at either end
/// (−∞ at x → 0⁺, → −e^{−x} for large x).
pub fn ln_one_minus_exp_neg(x: f64) -> f64 {
    if x < std::f64::consts::LN_2 { (-(-x).exp_m1()).ln() } else { (-(-x).exp()).ln_1p() }
}

/// x/(eˣ − 1) for x ≥ 0 (1 at x = 0, → 0 for large x).
pub fn x_over_expm1(x: f64) -> f64 {
    if x < 1e-12 {
        1.0 - 0.5 * x
    } else if x > 745.0 {
        0.0
    } else {
        x / x.exp_m1()
    }
}

/// Euler–Mascheroni constant.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Exponential integral E₁(x) = ∫₁^∞ e^{−xt}/t dt for x > 0.
///
/// x ≤ 1: series E₁ = −γ − ln x − Σₖ (−x)ᵏ/(k·k!); x > 1: continued fraction
/// E₁ = e^{−x}/(x + 1 − 1²/(x + 3 − 2²/(x + 5 − …))), evaluated by the modified Lentz
/// method (Abramowitz & Stegun 5.1.11 and 5.1.22).
pub fn exp_int1(x: f64) -> f64 {
    if !(x > 0.0) {
        return f64::INFINITY;
    }
    if x <= 1.0 {
        let mut sum = -EULER_GAMMA - x.ln();
        let mut term = 1.0;
        for k in 1..60 {
            let kf = k as f64;
            term *= -x / kf;
            let d = term / kf;
            sum -= d;
            if d.abs() < 1e-18 * sum.abs() {
                break;
            }
        }
        return sum;
    }
    let tiny = 1e-300;
    let mut b = x + 1.0;
    let mut c = 1.0 / tiny;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..300 {
        let an = -((i * i) as f64);
        b += 2.0;
        d = 1.0 / (an * d + b);
        c = b + an / c;
        let delta = c * d;
        h *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h * (-x).exp()
}

/// E₂(x) and E₃(x) from E₁ by the recurrence n Eₙ₊₁(x) = e^{−x} − x Eₙ(x).
pub fn exp_int3(x: f64) -> f64 {
    let ex = (-x).exp();
    let e2 = ex - x * exp_int1(x);
    0.5 * (ex - x * e2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debye3_matches_tabulated_values() {
        // Reference values: 40-digit adaptive quadrature of 3/x³ ∫₀ˣ t³/(eᵗ−1) dt
        // (mpmath 1.3, `quad`), rounded to 17 digits.
        let cases = [
            (0.5, 0.824_962_968_976_233_72),
            (1.0, 0.674_415_564_077_814_68),
            (2.0, 0.441_128_473_727_624_18),
            (3.0, 0.283_579_828_143_422_46),
            (5.0, 0.117_597_411_799_933_96),
            (10.0, 0.019_295_765_690_345_490),
        ];
        for (x, want) in cases {
            let got = debye3(x);
            assert!((got - want).abs() < 1e-13 * want, "D3({x}) = {got}, want {want}");
        }
        // large-x limit π⁴/(5x³)
        let x = 200.0;
        assert!((debye3(x) - PI.powi(4) / (5.0 * x * x * x)).abs() < 1e-15);
        // the two evaluations agree where they overlap (the switch is at x = 1)
        for x in [0.8, 1.0, 1.2] {
            let (a, b) = (debye_integral_series(x), debye_integral_sum(x));
            assert!((a - b).abs() < 2e-16 * a.max(1.0) * 4.0, "x = {x}: {a} vs {b}");
        }
    }

    #[test]
    fn exponential_integrals_match_tabulated_values() {
        // Reference values: mpmath 1.3 `e1` at 40 digits, rounded to 17 (they agree with
        // Abramowitz & Stegun Table 5.1 to its 10 digits).
        let cases = [
            (0.1, 1.822_923_958_419_390_6),
            (0.5, 0.559_773_594_776_160_81),
            (1.0, 0.219_383_934_395_520_27),
            (2.0, 0.048_900_510_708_061_120),
            (5.0, 0.001_148_295_591_275_325_8),
        ];
        for (x, want) in cases {
            let got = exp_int1(x);
            assert!((got - want).abs() < 1e-14 * want, "E1({x}) = {got}, want {want}");
        }
        // E3(1) = 0.10969196719776013684 (mpmath `expint(3, 1)`)
        assert!((exp_int3(1.0) - 0.109_691_967_197_760_1).abs() < 1e-14);
        // continuity at the series/continued-fraction switch
        assert!((exp_int1(1.0) - exp_int1(1.0 + 1e-13)).abs() < 1e-12);
    }

    #[test]
    fn helpers_have_the_right_limits() {
        assert!((ln_one_minus_exp_neg(1e-10) - (1e-10f64).ln()).abs() < 1e-9);
        assert!((ln_one_minus_exp_neg(40.0) + (-40.0f64).exp()).abs() < 1e-30);
        assert_eq!(x_over_expm1(0.0), 1.0);
        assert_eq!(x_over_expm1(1000.0), 0.0);
    }
}
