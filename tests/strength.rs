//! Tests of the Collins, Melosh & Ivanov (2004) strength model (docs/physics.md §4):
//! yield surfaces, thermal softening, moduli, tension cut-off, the elastic–plastic
//! update (radial return, rotation) and the Hugoniot elastic limit of a single
//! element in uniaxial strain (docs/physics.md §8).

use mesoshock::strength::*;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ---------------------------------------------------------------- thermal softening

#[test]
fn simon_melt_temperature_hand_values() {
    let p = StrengthParams::chondrule(); // T_m0 = 1373 K, a = 1.52 GPa, c = 4.05
    // P = 0: T_m = T_m0 = 1373 K.
    assert_eq!(melt_temperature(0.0, &p), 1373.0);
    // P = a = 1.52 GPa: T_m = 1373 · 2^(1/4.05);
    //   ln 2 / 4.05 = 0.693147 / 4.05 = 0.171147; e^0.171147 = 1.186666;
    //   1373 · 1.186666 = 1629.29 K.
    assert!((melt_temperature(1.52e9, &p) - 1629.29).abs() < 0.01);
    // P = 2a = 3.04 GPa: T_m = 1373 · 3^(1/4.05);
    //   ln 3 / 4.05 = 1.098612 / 4.05 = 0.271262; e^0.271262 = 1.311619;
    //   1373 · 1.311619 = 1800.85 K.
    assert!((melt_temperature(3.04e9, &p) - 1800.85).abs() < 0.01);
    // P = 10 GPa: P/a + 1 = 7.578947; ln = 2.025374; /4.05 = 0.500092;
    //   e^0.500092 = 1.648874; · 1373 = 2263.90 K.
    assert!((melt_temperature(10e9, &p) - 2263.90).abs() < 0.01);
    // Tension: P clamped to 0, T_m = T_m0 (also below −a, where the bare law is NaN).
    assert_eq!(melt_temperature(-1e8, &p), 1373.0);
    assert_eq!(melt_temperature(-5e9, &p), 1373.0);
    // Serpentine matrix T_m0.
    assert_eq!(melt_temperature(0.0, &StrengthParams::matrix(1098.0)), 1098.0);
}

#[test]
fn softening_factor_hand_values() {
    let p = StrengthParams::chondrule(); // ξ = 1.2
    // T = 300 K, P = 0: 1.2 (1373/300 − 1) = 1.2 · 3.576667 = 4.292; tanh 4.292 = 0.999626.
    assert!((softening_factor(300.0, 0.0, &p) - 0.999626).abs() < 1e-6);
    // T = 1000 K, P = 0: 1.2 (1.373 − 1) = 0.4476; tanh 0.4476 = 0.419924.
    assert!((softening_factor(1000.0, 0.0, &p) - 0.419924).abs() < 1e-6);
    // T = 1300 K, P = 1.52 GPa: T_m = 1629.292 K; 1629.292/1300 = 1.253302;
    //   1.2 · 0.253302 = 0.303962; tanh 0.303962 = 0.294934.
    assert!((softening_factor(1300.0, 1.52e9, &p) - 0.294934).abs() < 1e-6);
    // Serpentine matrix, T = 900 K, P = 0: 1.2 (1098/900 − 1) = 0.264; tanh = 0.258033.
    let m = StrengthParams::matrix(1098.0);
    assert!((softening_factor(900.0, 0.0, &m) - 0.258033).abs() < 1e-6);
}

#[test]
fn strength_vanishes_at_and_above_melt() {
    for p in [StrengthParams::chondrule(), StrengthParams::matrix(1098.0)] {
        for pressure in [0.0, 1e6, 1e9, 2e10] {
            let tm = melt_temperature(pressure, &p);
            assert!(tm >= p.melt_temperature);
            for d in [0.0, 0.5, 1.0] {
                assert_eq!(yield_strength(pressure, d, tm, &p), 0.0);
                assert_eq!(yield_strength(pressure, d, tm + 1.0, &p), 0.0);
                assert_eq!(yield_strength(pressure, d, 1e5, &p), 0.0);
                assert!(yield_strength(pressure, d, 0.99 * tm, &p) > 0.0);
            }
            assert_eq!(softening_factor(tm, pressure, &p), 0.0);
        }
    }
    // P < 0 (tension, P clamped to 0 in the Simon law): melt at T_m0 exactly.
    let p = StrengthParams::chondrule();
    let pt = -1e8; // above the intact cut-off (−0.595 GPa), so the cold strength is > 0
    assert!(yield_strength(pt, 0.0, 300.0, &p) > 0.0);
    assert_eq!(yield_strength(pt, 0.0, 1373.0, &p), 0.0);
    assert_eq!(yield_strength(pt, 0.0, 1400.0, &p), 0.0);
    assert!(yield_strength(pt, 0.0, 1372.0, &p) > 0.0);
    // Below P = −a (bare Simon law would be NaN): finite factor, 0 at T_m0.
    assert_eq!(softening_factor(1373.0, -3e9, &p), 0.0);
    let f = softening_factor(1000.0, -3e9, &p);
    assert!(f.is_finite() && (f - softening_factor(1000.0, 0.0, &p)).abs() == 0.0);
    // Softening is monotone in T.
    let mut prev = 1.0;
    for i in 1..=140 {
        let f = softening_factor(10.0 * i as f64, 0.0, &p);
        assert!((0.0..=1.0).contains(&f) && f <= prev);
        prev = f;
    }
}

// ---------------------------------------------------------------- yield surfaces

#[test]
fn lundborg_limits_and_damaged_below_intact() {
    for p in [StrengthParams::chondrule(), StrengthParams::matrix(1373.0)] {
        assert_eq!(intact_yield(0.0, &p), p.cohesion);
        let mut prev = 0.0;
        for k in 0..30 {
            let pr = 1e3 * 2f64.powi(k);
            let y = intact_yield(pr, &p);
            assert!(y > prev && y < p.strength_limit);
            prev = y;
        }
        assert!(rel(intact_yield(1e16, &p), p.strength_limit) < 1e-5);
        assert!(rel(intact_yield(1e20, &p), p.strength_limit) < 1e-9);
        // Y_d ≤ Y_i and Y_d = min(Y_d0 + μ_d P, Y_dm) in compression
        for k in -40..=40 {
            let pr = 1e9 * (k as f64 / 10.0);
            let yi = intact_yield(pr, &p);
            let yd = damaged_yield(pr, &p);
            assert!(yd >= 0.0 && yd <= yi, "P = {pr}: Yd {yd} Yi {yi}");
            for d in [0.0, 0.3, 1.0] {
                let y = yield_strength(pr, d, 0.0, &p);
                assert!(y >= 0.0 && y <= yi + 1e-9 * yi);
            }
        }
        assert_eq!(damaged_yield(0.0, &p), p.damaged_cohesion);
        assert!(rel(damaged_yield(1e6, &p), p.damaged_cohesion + p.damaged_friction * 1e6) < 1e-12);
        // with Y_dm = Y_m the cap Y_d ≤ Y_i (< Y_m at finite P) is the one that acts
        assert_eq!(damaged_yield(1e12, &p), intact_yield(1e12, &p));
        let mut low = p;
        low.damaged_limit = 0.1 * p.strength_limit;
        assert_eq!(damaged_yield(1e12, &low), low.damaged_limit);
        // blend: D = 0 intact, D = 1 damaged, linear between (T = 0: no softening)
        let pr = 5e7;
        assert_eq!(yield_strength(pr, 0.0, 0.0, &p), intact_yield(pr, &p));
        assert_eq!(yield_strength(pr, 1.0, 0.0, &p), damaged_yield(pr, &p));
        let mid = 0.5 * (intact_yield(pr, &p) + damaged_yield(pr, &p));
        assert!(rel(yield_strength(pr, 0.5, 0.0, &p), mid) < 1e-14);
    }
    // A damaged line above the intact curve is capped by the intact curve.
    let mut p = StrengthParams::matrix(1373.0);
    p.damaged_cohesion = 1e6;
    p.damaged_limit = 1e9;
    for pr in [-5e4, 0.0, 1e6, 1e8, 1e10] {
        assert!(damaged_yield(pr, &p) <= intact_yield(pr, &p));
    }
    assert_eq!(damaged_yield(0.0, &p), p.cohesion);
}

#[test]
fn tension_side_goes_below_cohesion_and_reaches_zero_at_cutoff() {
    for p in [StrengthParams::chondrule(), StrengthParams::matrix(1098.0)] {
        let pi = intact_tension_cutoff(&p);
        let pd = damaged_tension_cutoff(&p);
        assert!(intact_yield(0.5 * pi, &p) < p.cohesion);
        assert!(intact_yield(0.5 * pi, &p) > 0.0);
        assert!(intact_yield(pi, &p).abs() < 1e-6 * p.cohesion);
        assert_eq!(intact_yield(1.01 * pi, &p), 0.0);
        assert!(damaged_yield(0.5 * pd, &p) < p.damaged_cohesion);
        assert_eq!(damaged_yield(pd, &p), 0.0);
        assert_eq!(damaged_yield(2.0 * pd, &p), 0.0);
        for d in [0.0, 0.5, 1.0] {
            assert_eq!(yield_strength(-1e12, d, 300.0, &p), 0.0);
        }
    }
}

#[test]
fn tension_cutoff_physics_examples() {
    // Chondrule: Y0/μ (Y0/Ym − 1) = (1e9/1.2)(1/3.5 − 1) = 8.3333e8 · (−0.714286)
    //   = −5.952e8 Pa ≈ −0.60 GPa.
    let c = StrengthParams::chondrule();
    assert!(rel(intact_tension_cutoff(&c), -5.952_381e8) < 1e-6);
    assert!((intact_tension_cutoff(&c) / 1e9 - -0.60).abs() < 0.005);
    let check = c.cohesion / c.friction * (c.cohesion / c.strength_limit - 1.0);
    assert!(rel(intact_tension_cutoff(&c), check) < 1e-14);
    // Matrix: (1e5/1.2)(1e5/3.5e7 − 1) = 83333.3 · (−0.997143) = −83095 Pa ≈ −83 kPa.
    let m = StrengthParams::matrix(1098.0);
    assert!(rel(intact_tension_cutoff(&m), -83_095.238) < 1e-6);
    // Damaged (both): −Yd0/μd = −1e4/0.6 = −16 667 Pa.
    assert!(rel(damaged_tension_cutoff(&m), -16_666.667) < 1e-6);
    assert!(rel(damaged_tension_cutoff(&c), -16_666.667) < 1e-6);
    // Blend P_min = (1 − D) P_min,i + D P_min,d.
    assert_eq!(tension_cutoff(0.0, &m), intact_tension_cutoff(&m));
    assert_eq!(tension_cutoff(1.0, &m), damaged_tension_cutoff(&m));
    assert!(rel(tension_cutoff(0.25, &m), 0.75 * -83_095.238 + 0.25 * -16_666.667) < 1e-6);
    assert_eq!(tension_cutoff(-1.0, &m), tension_cutoff(0.0, &m));
    assert_eq!(tension_cutoff(2.0, &m), tension_cutoff(1.0, &m));
}

// ---------------------------------------------------------------- moduli, damage

#[test]
fn shear_modulus_from_poisson() {
    // ν = 0.23: 3(1 − 0.46)/(2 · 1.23) = 1.62/2.46 = 0.658537 ≈ 0.659
    assert!((shear_modulus(1.0, 0.23) - 0.659).abs() < 5e-4);
    assert!(rel(shear_modulus(1.3e11, 0.23), 1.3e11 * 1.62 / 2.46) < 1e-15);
    // ν = 0.25: 3 · 0.5 / 2.5 = 0.6
    assert!(rel(shear_modulus(1.0, 0.25), 0.6) < 1e-15);
}

#[test]
fn ivanov_fracture_strain() {
    let p = StrengthParams::chondrule();
    assert_eq!(fracture_strain(0.0, &p), 1e-4);
    assert_eq!(fracture_strain(3.1e8, &p), 1e-4); // B(P − Pc) = 1e-4 at 0.31 GPa
    assert!(rel(fracture_strain(2.3e9, &p), 0.02) < 1e-12); // 1e-11 · 2e9
    assert!(rel(damage_increment(5e-5, 0.0, &p), 0.5) < 1e-12);
    assert!(rel(damage_increment(5e-5, 2.3e9, &p), 2.5e-3) < 1e-12);
}

// ---------------------------------------------------------------- validation

#[test]
fn validation_refuses_each_bad_parameter() {
    type Edit = fn(&mut StrengthParams);
    let cases: &[(&str, Edit, &str)] = &[
        ("poisson", |p| p.poisson = 0.0, "0"),
        ("poisson", |p| p.poisson = 0.5, "0.5"),
        ("poisson", |p| p.poisson = -0.1, "-0.1"),
        ("poisson", |p| p.poisson = 0.7, "0.7"),
        ("strength_limit", |p| p.strength_limit = 0.5e9, "500000000"),
        ("damaged_limit", |p| p.damaged_limit = 5e3, "5000"),
        ("cohesion", |p| p.cohesion = -1.0, "-1"),
        ("friction", |p| p.friction = -0.1, "-0.1"),
        ("damaged_cohesion", |p| p.damaged_cohesion = -2.0, "-2"),
        ("damaged_friction", |p| p.damaged_friction = -0.6, "-0.6"),
        ("melt_temperature", |p| p.melt_temperature = 0.0, "0"),
        ("melt_temperature", |p| p.melt_temperature = -10.0, "-10"),
        ("simon_a", |p| p.simon_a = 0.0, "0"),
        ("simon_a", |p| p.simon_a = -1.52e9, "-1520000000"),
        ("simon_c", |p| p.simon_c = 0.0, "0"),
        ("simon_c", |p| p.simon_c = -4.05, "-4.05"),
        ("softening_xi", |p| p.softening_xi = 0.0, "0"),
        ("ivanov_a", |p| p.ivanov_a = 0.0, "0"),
        ("ivanov_b", |p| p.ivanov_b = -1e-11, "-0.00000000001"),
        ("ivanov_pc", |p| p.ivanov_pc = f64::INFINITY, "inf"),
        ("cohesion", |p| p.cohesion = f64::NAN, "NaN"),
    ];
    for (field, edit, value) in cases {
        let mut p = StrengthParams::chondrule();
        edit(&mut p);
        let err = p.validate().expect_err(field);
        assert!(err.starts_with(&format!("{field}: value {value} ")), "{field}: {err}");
        assert!(err.contains("must"), "{err}");
    }
    // Allowed edge values.
    let mut p = StrengthParams::chondrule();
    p.strength_limit = p.cohesion;
    p.damaged_limit = p.damaged_cohesion;
    p.friction = 0.0;
    p.cohesion = 1e9;
    p.ivanov_b = 0.0;
    p.validate().unwrap();
}

// ---------------------------------------------------------------- elastic–plastic update

/// Deterministic xorshift generator in [−1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn deviator(&mut self, scale: f64) -> Deviator {
        let xx = scale * self.next();
        let yy = scale * self.next();
        Deviator { xx, yy, xy: scale * self.next(), zz: -(xx + yy) }
    }
}

#[test]
fn radial_return_lands_on_surface_and_stays_traceless() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let g = 5e10;
    let mut n_yield = 0;
    for _ in 0..10_000 {
        let trial = rng.deviator(2e9);
        let y = 1e9 * (rng.next() + 1.0);
        let r = radial_return(trial, y, g);
        let rt = trial.j2().sqrt();
        if rt > y {
            n_yield += 1;
            assert!(r.yielded);
            assert!(rel(r.stress.j2().sqrt(), y) < 1e-13);
            assert_eq!(r.stress.trace(), 0.0);
            assert!(rel(r.plastic_strain, (rt - y) / (2.0 * g)) < 1e-12);
            // direction unchanged
            let f = y / rt;
            assert!((r.stress.xy - f * trial.xy).abs() <= 1e-15 * rt);
        } else {
            assert!(!r.yielded);
            assert_eq!(r.stress, trial);
            assert_eq!(r.plastic_strain, 0.0);
        }
    }
    assert!(n_yield > 1000 && n_yield < 9000);
    // Y = 0: all deviatoric stress removed.
    let r = radial_return(rng.deviator(1e8), 0.0, g);
    assert_eq!(r.stress.j2(), 0.0);
    // trial stress output is exactly traceless for arbitrary input
    for _ in 0..1000 {
        let mut s = rng.deviator(1e9);
        s.zz += 1e3 * rng.next(); // a small trace error, e.g. from a remap
        let rate = [rng.next() * 1e5, rng.next() * 1e5, rng.next() * 1e5];
        let t = trial_stress(s, rate, rng.next() * 1e6, g, 1e-9);
        assert_eq!(t.trace(), 0.0);
    }
}

#[test]
fn pure_rotation_preserves_j2() {
    let mut rng = Rng(12345);
    for &omega_dt in &[1e-6, 1e-3, 0.05, 0.3, 1.0] {
        let s0 = rng.deviator(1e9);
        let mut s = s0;
        for _ in 0..2000 {
            s = trial_stress(s, [0.0; 3], omega_dt / 1e-9, 7e10, 1e-9);
        }
        assert!(rel(s.j2(), s0.j2()) < 1e-12, "ωΔt {omega_dt}: {} vs {}", s.j2(), s0.j2());
        assert_eq!(s.trace(), 0.0);
        // the mean in-plane stress and s_zz are unchanged by a rotation about z
        assert!((s.zz - s0.zz).abs() < 1e-12 * 1e9);
    }
    // one full turn (2000 steps of 2π/2000) returns the initial stress
    let s0 = rng.deviator(1e9);
    let mut s = s0;
    let n = 2000;
    let w_dt = 2.0 * std::f64::consts::PI / n as f64;
    for _ in 0..n {
        s = trial_stress(s, [0.0; 3], w_dt, 1e10, 1.0);
    }
    for (a, b) in [(s.xx, s0.xx), (s.yy, s0.yy), (s.xy, s0.xy)] {
        assert!((a - b).abs() < 1e-9 * 1e9);
    }
}

/// Drive one element in uniaxial strain (only ε̇xx ≠ 0, compression) with constant
/// K and G, P = K|ε_v|, through [`update_cell`] until first yield. Returns
/// (|σ_xx| = P − s_xx at the first yielded step, √J₂ there, Y there, P there).
fn uniaxial_strain_first_yield(params: &StrengthParams, k: f64, t: f64, d_eps: f64) -> (f64, f64, f64, f64) {
    let rate = -1e5; // 1/s, compression
    let dt = d_eps / -rate;
    let g = shear_modulus(k, params.poisson);
    let mut eps = 0.0f64; // ε_v = ε_xx (negative in compression)
    let mut s = Deviator::ZERO;
    let (mut dmg, mut ep) = (0.0, 0.0);
    for _ in 0..10_000_000 {
        let p_old = -k * eps;
        let u = update_cell(s, [rate, 0.0, 0.0], 0.0, dt, k, p_old, t, dmg, ep, params);
        eps += rate * dt;
        let p_new = -k * eps;
        if u.yielded {
            let sigma = p_new - u.stress.xx; // −σ_xx, positive in compression
            return (sigma, u.stress.j2().sqrt(), u.yield_strength, p_new);
        }
        // elastic: s_xx = (4/3) G ε, s_yy = s_zz = −(2/3) G ε
        assert!((u.stress.xx - 4.0 / 3.0 * g * eps).abs() < 1e-6 * g * eps.abs() + 1e-3);
        assert!((u.stress.yy - u.stress.zz).abs() < 1e-6 * g * eps.abs() + 1e-3);
        s = u.stress;
        dmg = u.damage;
        ep = u.plastic_strain;
    }
    panic!("no yield");
}

#[test]
fn hel_constant_strength() {
    // Constant Y: no friction, T = 0 (no softening).
    let mut p = StrengthParams::chondrule();
    p.friction = 0.0;
    p.damaged_friction = 0.0;
    let k = 1.3e11;
    let y = p.cohesion;
    // σ_HEL = √3 (1 − ν)/(1 − 2ν) Y_J2 = 2.469776 · 1 GPa for ν = 0.23
    let hel = 3f64.sqrt() * (1.0 - p.poisson) / (1.0 - 2.0 * p.poisson) * y;
    assert!(rel(hel, 2.469_776e9) < 1e-6);
    // yield strain √3 Y/(2G) = 1.0116e-2; 5e-7 per step ≈ 20 000 steps
    let (sigma, rj2, yy, _) = uniaxial_strain_first_yield(&p, k, 0.0, 5e-7);
    assert!(rel(rj2, yy) < 1e-12);
    assert_eq!(yy, y);
    let err = rel(sigma, hel);
    eprintln!("HEL constant Y: σ = {sigma:.6e} Pa, formula {hel:.6e} Pa, rel. error {err:.2e}");
    assert!(err < 1e-3);
}

#[test]
fn hel_pressure_dependent_strength() {
    // Chondrule Lundborg strength (with the 300 K Ohnaka factor and its Simon
    // pressure dependence). First yield where (2/√3) G ε = Y(P) with P = K ε; then
    // σ_HEL = (K + 4G/3) ε = √3 (1 − ν)/(1 − 2ν) Y(P*).
    let p = StrengthParams::chondrule();
    let k = 1.3e11;
    let t = 300.0;
    let g = shear_modulus(k, p.poisson);
    let f = |pr: f64| 2.0 / 3f64.sqrt() * g / k * pr - yield_strength(pr, 0.0, t, &p);
    let (lo, hi) = (0.0, 1e11);
    assert!(f(lo) < 0.0 && f(hi) > 0.0);
    let (lo, hi) = mesoshock::roots::bisect(lo, hi, 200, mesoshock::roots::never, |pr| !(f(pr) > 0.0));
    let p_star = 0.5 * (lo + hi);
    let y_star = yield_strength(p_star, 0.0, t, &p);
    let hel = 3f64.sqrt() * (1.0 - p.poisson) / (1.0 - 2.0 * p.poisson) * y_star;
    assert!(rel(hel, p_star * (1.0 + 4.0 * g / (3.0 * k))) < 1e-9);
    let (sigma, rj2, yy, p_yield) = uniaxial_strain_first_yield(&p, k, t, 5e-7);
    assert!(rel(rj2, yy) < 1e-12);
    let err = rel(sigma, hel);
    eprintln!(
        "HEL Lundborg: P* = {p_star:.5e} Pa, Y* = {y_star:.5e} Pa, σ = {sigma:.6e} Pa, \
         formula {hel:.6e} Pa, rel. error {err:.2e} (P at yield {p_yield:.5e})"
    );
    assert!(err < 1e-2);
}

#[test]
fn shear_loading_accumulates_plastic_strain_and_damage() {
    // Simple shear ε̇xy only, matrix at 300 K and P = 0: after yield, each step adds
    // Δε_p ≈ ε̇xy Δt (all further shear is plastic) and ΔD = Δε_p/1e-4.
    let p = StrengthParams::matrix(1098.0);
    let k = 1e9;
    let rate = 1e4;
    let dt = 1e-10; // ε̇xy Δt = 1e-6
    let mut s = Deviator::ZERO;
    let (mut d, mut ep) = (0.0, 0.0);
    let mut first_yield = None;
    for n in 0..400 {
        let u = update_cell(s, [0.0, 0.0, rate], 0.0, dt, k, 0.0, 300.0, d, ep, &p);
        assert!(u.stress.j2().sqrt() <= u.yield_strength * (1.0 + 1e-12));
        assert!(u.damage >= d && u.damage <= 1.0);
        if u.yielded && first_yield.is_none() {
            first_yield = Some(n);
        }
        s = u.stress;
        d = u.damage;
        ep = u.plastic_strain;
    }
    // elastic shear strain at yield: Y/(2G) = 0.1 MPa · 0.99963 / (2 · 0.6585 GPa) ≈ 7.6e-5
    let n0 = first_yield.unwrap();
    assert!((70..=80).contains(&n0), "first yield at step {n0}");
    assert_eq!(d, 1.0);
    // additive split in pure shear: total ε_xy = 400 · 1e-6 = ε_p + s_xy/(2G)
    let g = shear_modulus(k, p.poisson);
    assert!((ep + s.xy / (2.0 * g) - 4e-4).abs() < 1e-15);
    assert!(ep > 3.9e-4 && ep < 4e-4);
    // fully damaged: strength is the damaged cohesion (softened)
    let y_d = yield_strength(0.0, 1.0, 300.0, &p);
    assert!(rel(s.j2().sqrt(), y_d) < 1e-12);
    assert!(rel(y_d, 1e4 * softening_factor(300.0, 0.0, &p)) < 1e-12);
}
