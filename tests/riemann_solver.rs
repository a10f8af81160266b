//! Verification of the exact Riemann solver in `tests/support/riemann.rs`
//! against published values (Toro, 3rd ed., Tables 4.1/4.2; Sod 1978) and
//! against the jump conditions / isentropic relations it must satisfy.
//!
//! Run with `cargo test --release --test riemann_solver -- --nocapture` to see
//! the numbers.

#[path = "support/riemann.rs"]
mod riemann;

use riemann::{GasState, RiemannSolution, cell_averaged_density, specific_internal_energy};

const TIGHT: f64 = 1e-10;

fn ideal(rho: f64, u: f64, p: f64) -> GasState {
    GasState { rho, u, p, gamma: 1.4, p_inf: 0.0 }
}

fn water() -> GasState {
    GasState { rho: 1000.0, u: 0.0, p: 1e9, gamma: 4.4, p_inf: 6e8 }
}

fn air() -> GasState {
    GasState { rho: 50.0, u: 0.0, p: 1e5, gamma: 1.4, p_inf: 0.0 }
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs().max(f64::MIN_POSITIVE)
}

fn assert_rel(what: &str, a: f64, b: f64, scale: f64, tol: f64) {
    let r = rel(a, b, scale);
    assert!(r <= tol, "{what}: {a:.17e} vs {b:.17e}, relative difference {r:.3e} > {tol:.1e}");
}

/// Rankine-Hugoniot conditions across a shock of speed `s` separating the
/// upstream state `k` from the star state `(rho, u, p)` (same EOS as `k`).
/// Returns the largest relative residual of the mass, momentum and energy jumps.
fn rankine_hugoniot_residual(k: &GasState, rho: f64, u: f64, p: f64, s: f64) -> f64 {
    let (g, pi) = (k.gamma, k.p_inf);
    let w0 = k.u - s;
    let w1 = u - s;
    // Mass flux.
    let m0 = k.rho * w0;
    let m1 = rho * w1;
    let r_mass = rel(m0, m1, m0.abs().max(m1.abs()));
    // Momentum flux in the shock frame.
    let q0 = k.rho * w0 * w0 + k.p;
    let q1 = rho * w1 * w1 + p;
    let r_mom = rel(q0, q1, q0.abs().max(q1.abs()));
    // Energy flux in the shock frame: m (h + w^2/2) with h = e + p/rho.
    let e0 = specific_internal_energy(k.rho, k.p, g, pi);
    let e1 = specific_internal_energy(rho, p, g, pi);
    let h0 = e0 + k.p / k.rho + 0.5 * w0 * w0;
    let h1 = e1 + p / rho + 0.5 * w1 * w1;
    let r_en = rel(h0, h1, h0.abs().max(h1.abs()));
    // Hugoniot in energy form: e1 - e0 = (p0 + p1)/2 (1/rho0 - 1/rho1).
    let lhs = e1 - e0;
    let rhs = 0.5 * (k.p + p) * (1.0 / k.rho - 1.0 / rho);
    let r_hug = rel(lhs, rhs, e0.abs().max(e1.abs()));
    r_mass.max(r_mom).max(r_en).max(r_hug)
}

/// Isentrope and Riemann invariant across a rarefaction (`sign` = -1 for a
/// left wave, +1 for a right wave). Returns the largest relative residual.
fn rarefaction_residual(k: &GasState, rho: f64, u: f64, p: f64, sign: f64) -> f64 {
    let g = k.gamma;
    let ent0 = (k.p + k.p_inf) / k.rho.powf(g);
    let ent1 = (p + k.p_inf) / rho.powf(g);
    let r_ent = rel(ent0, ent1, ent0);
    let c0 = k.sound_speed();
    let c1 = (g * (p + k.p_inf) / rho).sqrt();
    // Left wave: u + 2c/(g-1) constant; right wave: u - 2c/(g-1) constant.
    let j0 = k.u - sign * 2.0 * c0 / (g - 1.0);
    let j1 = u - sign * 2.0 * c1 / (g - 1.0);
    let r_inv = rel(j0, j1, k.u.abs() + 2.0 * c0 / (g - 1.0));
    r_ent.max(r_inv)
}

/// Check every wave of a solution: RH across shocks (with the shock speed
/// recomputed independently from the mass jump), isentrope + invariant across
/// rarefactions including interior fan points, the fan characteristic
/// condition u -+ c = xi, and continuity of p, u at the contact.
/// Returns the largest relative residual found.
fn check_wave_structure(sol: &RiemannSolution) -> f64 {
    let (l, r) = (sol.left, sol.right);
    let (ps, us) = (sol.p_star, sol.u_star);
    let mut worst: f64 = 0.0;

    // Left wave.
    if let Some(s) = sol.left_shock_speed() {
        assert!(ps > l.p, "left shock must compress");
        worst = worst.max(rankine_hugoniot_residual(&l, sol.rho_star_left, us, ps, s));
        let s_mass = (sol.rho_star_left * us - l.rho * l.u) / (sol.rho_star_left - l.rho);
        worst = worst.max(rel(s, s_mass, s.abs() + l.sound_speed()));
        assert!(s < us, "left shock must be left of the contact");
    } else {
        assert!(ps <= l.p, "left rarefaction must expand");
        worst = worst.max(rarefaction_residual(&l, sol.rho_star_left, us, ps, -1.0));
        let (head, tail) = (sol.left_head, sol.left_tail);
        worst = worst.max(rel(head, l.u - l.sound_speed(), l.u.abs() + l.sound_speed()));
        let c_star = (l.gamma * (ps + l.p_inf) / sol.rho_star_left).sqrt();
        worst = worst.max(rel(tail, us - c_star, us.abs() + l.sound_speed()));
        assert!(head <= tail && tail <= us);
        for i in 1..20 {
            let xi = head + (tail - head) * i as f64 / 20.0;
            let q = sol.sample(xi);
            assert!(q.left_material);
            worst = worst.max(rarefaction_residual(&l, q.rho, q.u, q.p, -1.0));
            let c = (l.gamma * (q.p + l.p_inf) / q.rho).sqrt();
            worst = worst.max(rel(q.u - c, xi, l.u.abs() + l.sound_speed()));
        }
    }

    // Right wave.
    if let Some(s) = sol.right_shock_speed() {
        assert!(ps > r.p, "right shock must compress");
        worst = worst.max(rankine_hugoniot_residual(&r, sol.rho_star_right, us, ps, s));
        let s_mass = (sol.rho_star_right * us - r.rho * r.u) / (sol.rho_star_right - r.rho);
        worst = worst.max(rel(s, s_mass, s.abs() + r.sound_speed()));
        assert!(s > us, "right shock must be right of the contact");
    } else {
        assert!(ps <= r.p, "right rarefaction must expand");
        worst = worst.max(rarefaction_residual(&r, sol.rho_star_right, us, ps, 1.0));
        let (head, tail) = (sol.right_head, sol.right_tail);
        worst = worst.max(rel(head, r.u + r.sound_speed(), r.u.abs() + r.sound_speed()));
        let c_star = (r.gamma * (ps + r.p_inf) / sol.rho_star_right).sqrt();
        worst = worst.max(rel(tail, us + c_star, us.abs() + r.sound_speed()));
        assert!(us <= tail && tail <= head);
        for i in 1..20 {
            let xi = tail + (head - tail) * i as f64 / 20.0;
            let q = sol.sample(xi);
            assert!(!q.left_material);
            worst = worst.max(rarefaction_residual(&r, q.rho, q.u, q.p, 1.0));
            let c = (r.gamma * (q.p + r.p_inf) / q.rho).sqrt();
            worst = worst.max(rel(q.u + c, xi, r.u.abs() + r.sound_speed()));
        }
    }

    // Contact: p and u continuous, density (generally) not; material flag flips.
    let eps = 1e-9 * (us.abs() + l.sound_speed() + r.sound_speed());
    let a = sol.sample(us - eps);
    let b = sol.sample(us + eps);
    assert!(a.left_material && !b.left_material);
    let pscale = ps.abs() + l.p_inf.min(r.p_inf) + f64::MIN_POSITIVE;
    worst = worst.max(rel(a.p, b.p, pscale));
    worst = worst.max(rel(a.u, b.u, us.abs() + l.sound_speed().min(r.sound_speed())));
    assert_eq!(a.rho, sol.rho_star_left);
    assert_eq!(b.rho, sol.rho_star_right);
    // Far field is untouched, energy matches each side's EOS.
    let (sl, sr) = sol.shock_or_head_speeds();
    let far_l = sol.sample(sl - 1.0 - sl.abs());
    let far_r = sol.sample(sr + 1.0 + sr.abs());
    assert!(far_l.rho == l.rho && far_l.u == l.u && far_l.p == l.p && far_l.left_material);
    assert!(far_r.rho == r.rho && far_r.u == r.u && far_r.p == r.p && !far_r.left_material);
    assert_rel("far-left e", far_l.e, l.internal_energy(), l.internal_energy(), 1e-15);
    assert_rel("far-right e", far_r.e, r.internal_energy(), r.internal_energy(), 1e-15);
    worst
}

/// Root of the pressure function by plain bisection: an independent check of
/// the Newton iteration. Only for ideal gases with common gamma.
fn bisection_p_star(l: GasState, r: GasState) -> f64 {
    let g = l.gamma;
    let f = |p: f64, s: &GasState| {
        if p > s.p {
            let a = 2.0 / ((g + 1.0) * s.rho);
            let b = (g - 1.0) / (g + 1.0) * s.p;
            (p - s.p) * (a / (p + b)).sqrt()
        } else {
            2.0 * s.sound_speed() / (g - 1.0) * ((p / s.p).powf((g - 1.0) / (2.0 * g)) - 1.0)
        }
    };
    let h = |p: f64| f(p, &l) + f(p, &r) + r.u - l.u;
    let (lo, hi) = mesoshock::roots::bisect(0.0, 1.0e6, 400, mesoshock::roots::never, |p| h(p) < 0.0);
    0.5 * (lo + hi)
}

struct ToroCase {
    name: &'static str,
    left: GasState,
    right: GasState,
    // (value, tolerance = one unit in the last published digit)
    p_star: (f64, f64),
    u_star: (f64, f64),
    rho_star_left: (f64, f64),
    rho_star_right: (f64, f64),
    left_shock: bool,
    right_shock: bool,
}

/// Toro (2009) Table 4.1 initial data and Table 4.2 exact star values, gamma = 1.4.
fn toro_cases() -> Vec<ToroCase> {
    vec![
        ToroCase {
            name: "Toro test 1 (Sod-like)",
            left: ideal(1.0, 0.0, 1.0),
            right: ideal(0.125, 0.0, 0.1),
            p_star: (0.30313, 1e-5),
            u_star: (0.92745, 1e-5),
            rho_star_left: (0.42632, 1e-5),
            rho_star_right: (0.26557, 1e-5),
            left_shock: false,
            right_shock: true,
        },
        ToroCase {
            name: "Toro test 2 (123 problem)",
            left: ideal(1.0, -2.0, 0.4),
            right: ideal(1.0, 2.0, 0.4),
            p_star: (0.00189, 1e-5),
            u_star: (0.0, 1e-5),
            rho_star_left: (0.02185, 1e-5),
            rho_star_right: (0.02185, 1e-5),
            left_shock: false,
            right_shock: false,
        },
        ToroCase {
            name: "Toro test 3 (left blast wave)",
            left: ideal(1.0, 0.0, 1000.0),
            right: ideal(1.0, 0.0, 0.01),
            p_star: (460.894, 1e-3),
            u_star: (19.5975, 1e-4),
            rho_star_left: (0.57506, 1e-5),
            rho_star_right: (5.99924, 1e-5),
            left_shock: false,
            right_shock: true,
        },
        ToroCase {
            name: "Toro test 4 (right blast wave)",
            left: ideal(1.0, 0.0, 0.01),
            right: ideal(1.0, 0.0, 100.0),
            p_star: (46.0950, 1e-4),
            u_star: (-6.19633, 1e-5),
            rho_star_left: (5.99242, 1e-5),
            rho_star_right: (0.57511, 1e-5),
            left_shock: true,
            right_shock: false,
        },
        ToroCase {
            name: "Toro test 5 (shock collision)",
            left: ideal(5.99924, 19.5975, 460.894),
            right: ideal(5.99242, -6.19633, 46.0950),
            // The book's last digits for test 5 are slightly off the exact root
            // (1691.6470, 8.6897744; confirmed by bisection and by the jump
            // conditions below), hence the wider tolerances here.
            p_star: (1691.64, 1e-2),
            u_star: (8.68975, 3e-5),
            rho_star_left: (14.2823, 1e-4),
            rho_star_right: (31.0426, 1e-4),
            left_shock: true,
            right_shock: true,
        },
    ]
}

#[test]
fn toro_table_4_2_star_states() {
    for c in toro_cases() {
        let sol = RiemannSolution::solve(c.left, c.right).expect(c.name);
        println!(
            "{:<32} p*={:.10e} u*={:+.10e} rho*L={:.10e} rho*R={:.10e} waves=({}, {}) iters={}",
            c.name,
            sol.p_star,
            sol.u_star,
            sol.rho_star_left,
            sol.rho_star_right,
            if sol.left_is_shock { "shock" } else { "rarefaction" },
            if sol.right_is_shock { "shock" } else { "rarefaction" },
            sol.iterations
        );
        let check = |what: &str, got: f64, (want, tol): (f64, f64)| {
            assert!((got - want).abs() <= tol, "{}: {what} = {got:.8} but Toro Table 4.2 gives {want} (tolerance {tol})", c.name);
        };
        check("p*", sol.p_star, c.p_star);
        check("u*", sol.u_star, c.u_star);
        check("rho*L", sol.rho_star_left, c.rho_star_left);
        check("rho*R", sol.rho_star_right, c.rho_star_right);
        assert_eq!(sol.left_is_shock, c.left_shock, "{}: left wave type", c.name);
        assert_eq!(sol.right_is_shock, c.right_shock, "{}: right wave type", c.name);

        // Independent cross-checks: jump conditions and isentropes to 1e-10,
        // and an independent bisection root of the pressure function.
        let worst = check_wave_structure(&sol);
        let p_bis = bisection_p_star(c.left, c.right);
        let r_bis = rel(sol.p_star, p_bis, sol.p_star);
        println!("{:<32} max RH/isentrope residual = {worst:.2e}, |p*-p*_bisection|/p* = {r_bis:.2e}", "");
        assert!(worst <= TIGHT, "{}: wave residual {worst:e}", c.name);
        assert!(r_bis <= 1e-12, "{}: Newton vs bisection {r_bis:e}", c.name);
        assert!(sol.iterations <= 20, "{}: {} iterations", c.name, sol.iterations);
    }
}

#[test]
fn sod_profile_at_t_0_25() {
    let sol = RiemannSolution::solve(ideal(1.0, 0.0, 1.0), ideal(0.125, 0.0, 0.1)).unwrap();
    let s = sol.right_shock_speed().expect("Sod has a right shock");
    assert!(sol.left_shock_speed().is_none());
    let (head, shock) = sol.shock_or_head_speeds();
    assert_eq!(shock, s);
    println!(
        "Sod: shock speed {s:.6}, contact {:.6}, rarefaction head {head:.6}, tail {:.6}, rho*L {:.6}, rho*R {:.6}, p* {:.6}",
        sol.contact_speed(),
        sol.left_tail,
        sol.rho_star_left,
        sol.rho_star_right,
        sol.p_star
    );
    assert!((s - 1.7522).abs() < 1e-4, "shock speed {s}");
    assert!((sol.contact_speed() - 0.9275).abs() < 1e-4);
    assert!((sol.rho_star_left - 0.4263).abs() < 1e-4);
    assert!((sol.rho_star_right - 0.2656).abs() < 1e-4);
    assert!((head + 1.4f64.sqrt()).abs() < 1e-12); // head = -c_L = -sqrt(1.4)
    assert!((sol.left_tail - (-0.07027)).abs() < 1e-4);

    // Profile at t = 0.25 on [0, 1] with x0 = 0.5: shock at ~0.938, contact at ~0.732,
    // fan between ~0.204 and ~0.482.
    let (x0, t) = (0.5, 0.25);
    let at = |x: f64| sol.sample_at(x, x0, t);
    let x_shock = x0 + s * t;
    let x_contact = x0 + sol.contact_speed() * t;
    println!("Sod t=0.25: x_shock = {x_shock:.6}, x_contact = {x_contact:.6}");
    assert!((x_shock - 0.93805).abs() < 1e-4);
    assert!((x_contact - 0.73186).abs() < 1e-4);
    assert_eq!(at(0.1).rho, 1.0);
    assert_eq!(at(0.99).rho, 0.125);
    assert!((at(0.6).rho - 0.42632).abs() < 1e-5);
    assert!((at(0.85).rho - 0.26557).abs() < 1e-5);
    assert!((at(0.85).p - 0.30313).abs() < 1e-5 && (at(0.6).u - 0.92745).abs() < 1e-5);
    assert!(at(0.6).left_material && !at(0.85).left_material);
    // Specific internal energy in the star regions: e = p/((gamma-1) rho).
    assert!((at(0.6).e - 0.30313 / (0.4 * 0.42632)).abs() < 1e-4);
    assert!((at(0.85).e - 0.30313 / (0.4 * 0.26557)).abs() < 1e-4);
    // Density is monotone decreasing through the fan.
    let mut prev = f64::INFINITY;
    for i in 0..=100 {
        let x = 0.2 + 0.3 * i as f64 / 100.0;
        let r = at(x).rho;
        assert!(r <= prev + 1e-15);
        prev = r;
    }
}

#[test]
fn water_air_stiffened_gas_tube() {
    let (l, r) = (water(), air());
    let sol = RiemannSolution::solve(l, r).expect("water-air");
    let (sl, sr) = sol.shock_or_head_speeds();
    println!("water-air: p* = {:.10e} Pa, u* = {:.10e} m/s, rho*L = {:.10e}, rho*R = {:.10e}", sol.p_star, sol.u_star, sol.rho_star_left, sol.rho_star_right);
    println!(
        "water-air: rarefaction head {sl:.6} m/s, tail {:.6} m/s, contact {:.6} m/s, air shock {sr:.6} m/s, iters {}",
        sol.left_tail, sol.u_star, sol.iterations
    );
    assert!(!sol.left_is_shock, "water expands");
    assert!(sol.right_is_shock, "air is shocked");
    assert!(sol.p_star < l.p && sol.p_star > r.p);
    assert!(sol.u_star > 0.0);
    let c_water = (4.4f64 * 1.6e9 / 1000.0).sqrt();
    assert_rel("water head = -c_water", sl, -c_water, c_water, 1e-14);

    let worst = check_wave_structure(&sol);
    println!("water-air: max RH/isentrope residual = {worst:.2e}");
    assert!(worst <= TIGHT);

    // Explicit stiffened isentrope (p + p_inf)/rho^gamma on the water side and RH on the air side.
    let ent = |p: f64, rho: f64| (p + 6e8) / rho.powf(4.4);
    assert_rel("water isentrope", ent(sol.p_star, sol.rho_star_left), ent(l.p, l.rho), ent(l.p, l.rho), TIGHT);
    let s = sol.right_shock_speed().unwrap();
    assert!(rankine_hugoniot_residual(&r, sol.rho_star_right, sol.u_star, sol.p_star, s) <= TIGHT);
    // Air density jump bounded by the strong-shock limit (gamma+1)/(gamma-1) = 6.
    assert!(sol.rho_star_right / r.rho < 6.0);
    // Energies are per material: stiffened in water, ideal in air.
    let a = sol.sample(sol.u_star - 1.0);
    let b = sol.sample(sol.u_star + 1.0);
    assert_rel("water e*", a.e, (sol.p_star + 4.4 * 6e8) / (3.4 * sol.rho_star_left), a.e, 1e-14);
    assert_rel("air e*", b.e, sol.p_star / (0.4 * sol.rho_star_right), b.e, 1e-14);

    // Mirror image (air left, water right, velocities negated) gives the same p*, -u*.
    let m = RiemannSolution::solve(r, l).unwrap();
    assert_rel("mirror p*", m.p_star, sol.p_star, sol.p_star, 1e-12);
    assert_rel("mirror u*", m.u_star, -sol.u_star, sol.u_star, 1e-12);
    assert!(m.left_is_shock && !m.right_is_shock);
    assert!(check_wave_structure(&m) <= TIGHT);
}

/// Integral over [a, b] of a sampled quantity, split at the wave positions.
fn integrate(sol: &RiemannSolution, x0: f64, t: f64, a: f64, b: f64, n: usize, q: impl Fn(&riemann::Sample, &GasState) -> f64) -> f64 {
    let mut pts = vec![a];
    pts.extend(sol.breakpoint_speeds().iter().map(|s| x0 + s * t).filter(|&x| x > a && x < b));
    pts.push(b);
    let mut total = 0.0;
    for w in pts.windows(2) {
        let h = (w[1] - w[0]) / n as f64;
        for k in 0..n {
            let s = sol.sample_at(w[0] + (k as f64 + 0.5) * h, x0, t);
            let eos = if s.left_material { &sol.left } else { &sol.right };
            total += q(&s, eos) * h;
        }
    }
    total
}

#[test]
fn conservation_of_sampled_profiles() {
    let mut cases: Vec<(&str, GasState, GasState)> = toro_cases().into_iter().map(|c| (c.name, c.left, c.right)).collect();
    cases.push(("water-air", water(), air()));
    cases.push(("air-water (mirror)", air(), water()));
    for (name, l, r) in cases {
        let sol = RiemannSolution::solve(l, r).unwrap();
        let (sl, sr) = sol.shock_or_head_speeds();
        // Domain [0, 1], x0 = 0.5; choose t so that all waves stay within 0.4 of x0.
        let (a, b, x0) = (0.0, 1.0, 0.5);
        let t = 0.4 / sl.abs().max(sr.abs());
        let ncell = 2000;
        let dx = (b - a) / ncell as f64;
        let edges: Vec<f64> = (0..ncell).map(|i| a + i as f64 * dx).collect();
        let avg = cell_averaged_density(&sol, x0, t, &edges, dx);
        let mass: f64 = avg.iter().sum::<f64>() * dx;
        let mass0 = l.rho * (x0 - a) + r.rho * (b - x0);
        let expected = mass0 + t * (l.rho * l.u - r.rho * r.u);
        let err_mass = rel(mass, expected, expected);

        // Independent check of the averaging: naive midpoint sampling (no
        // splitting at the waves) converges to the same integral.
        let nfine = 400_000;
        let h = (b - a) / nfine as f64;
        let naive: f64 = (0..nfine).map(|k| sol.sample_at(a + (k as f64 + 0.5) * h, x0, t).rho).sum::<f64>() * h;
        let err_naive = rel(naive, expected, expected);

        // Momentum and total energy with their boundary fluxes.
        let mom = integrate(&sol, x0, t, a, b, 20_000, |s, _| s.rho * s.u);
        let mom_exp = (l.rho * l.u) * (x0 - a) + (r.rho * r.u) * (b - x0) + t * ((l.rho * l.u * l.u + l.p) - (r.rho * r.u * r.u + r.p));
        let en_density = |g: &GasState| g.rho * (g.internal_energy() + 0.5 * g.u * g.u);
        let en = integrate(&sol, x0, t, a, b, 20_000, |s, _| s.rho * (s.e + 0.5 * s.u * s.u));
        let en_exp = en_density(&l) * (x0 - a) + en_density(&r) * (b - x0) + t * (l.u * (en_density(&l) + l.p) - r.u * (en_density(&r) + r.p));
        let mom_scale =
            (l.rho * l.u).abs().max((r.rho * r.u).abs()) + t * (l.p.abs() + r.p.abs()) + (l.rho + r.rho) * (l.sound_speed() + r.sound_speed()) * 1e-3;
        let err_mom = (mom - mom_exp).abs() / mom_scale;
        let err_en = rel(en, en_exp, en_exp);
        println!("{name:<32} t={t:.4e}: mass rel err {err_mass:.2e} (naive unsplit sampling {err_naive:.2e}), momentum {err_mom:.2e}, energy {err_en:.2e}");
        assert!(err_mass <= 1e-6, "{name}: mass error {err_mass:e}");
        assert!(err_naive <= 1e-4, "{name}: naive mass error {err_naive:e}");
        assert!(err_mom <= 1e-6, "{name}: momentum error {err_mom:e}");
        assert!(err_en <= 1e-6, "{name}: energy error {err_en:e}");
    }
}

#[test]
fn cell_averages_are_exact_on_piecewise_constant_parts() {
    let sol = RiemannSolution::solve(ideal(1.0, 0.0, 1.0), ideal(0.125, 0.0, 0.1)).unwrap();
    let (x0, t) = (0.5, 0.25);
    let xc = x0 + sol.contact_speed() * t;
    let dx = 0.01;
    // One cell straddling the contact, one in each star region, and t = 0 data.
    let edges = [xc - 0.3 * dx, 0.6, 0.85, 0.0];
    let avg = cell_averaged_density(&sol, x0, t, &edges, dx);
    let want = (0.3 * sol.rho_star_left + 0.7 * sol.rho_star_right) / 1.0;
    assert_rel("contact cell", avg[0], want, want, 1e-13);
    assert_rel("star-left cell", avg[1], sol.rho_star_left, 1.0, 1e-14);
    assert_rel("star-right cell", avg[2], sol.rho_star_right, 1.0, 1e-14);
    assert_rel("left cell", avg[3], 1.0, 1.0, 1e-15);
    let init = cell_averaged_density(&sol, x0, 0.0, &[x0 - 0.25 * dx], dx);
    assert_rel("t=0 cell", init[0], 0.25 * 1.0 + 0.75 * 0.125, 1.0, 1e-14);
    // Cell averages converge to point values in the fan as dx -> 0.
    let xf = 0.35;
    let fine = cell_averaged_density(&sol, x0, t, &[xf - 5e-7], 1e-6);
    assert_rel("fan cell", fine[0], sol.sample_at(xf, x0, t).rho, 1.0, 1e-10);
}

#[test]
fn degenerate_and_vacuum_cases() {
    // Identical states: nothing happens.
    let s = ideal(1.3, 0.7, 2.1);
    let sol = RiemannSolution::solve(s, s).unwrap();
    assert_rel("trivial p*", sol.p_star, 2.1, 2.1, 1e-13);
    assert_rel("trivial u*", sol.u_star, 0.7, 1.0, 1e-13);
    // Stationary contact between different densities (and different materials).
    let l = GasState { rho: 1000.0, u: 3.0, p: 2e5, gamma: 4.4, p_inf: 6e8 };
    let r = GasState { rho: 1.2, u: 3.0, p: 2e5, gamma: 1.4, p_inf: 0.0 };
    let sol = RiemannSolution::solve(l, r).unwrap();
    assert_rel("contact p*", sol.p_star, 2e5, 2e5, 1e-12);
    assert_rel("contact u*", sol.u_star, 3.0, 3.0, 1e-12);
    assert_rel("contact rho*L", sol.rho_star_left, 1000.0, 1000.0, 1e-12);
    assert_rel("contact rho*R", sol.rho_star_right, 1.2, 1.2, 1e-12);
    // Vacuum generation: u_R - u_L >= 2 c_L/(g-1) + 2 c_R/(g-1) = 10 sqrt(1.4) ~ 11.83.
    let err = RiemannSolution::solve(ideal(1.0, -6.0, 1.0), ideal(1.0, 6.0, 1.0));
    assert!(err.is_err(), "expected vacuum error");
    println!("vacuum case: {}", err.err().unwrap());
    assert!(RiemannSolution::solve(ideal(1.0, -5.9, 1.0), ideal(1.0, 5.9, 1.0)).is_ok());
    // Invalid input.
    assert!(RiemannSolution::solve(ideal(-1.0, 0.0, 1.0), ideal(1.0, 0.0, 1.0)).is_err());
    assert!(RiemannSolution::solve(ideal(1.0, 0.0, 1.0), GasState { gamma: 1.0, ..ideal(1.0, 0.0, 1.0) }).is_err());
    // Strong shock collision in water (stiffened gas, both waves shocks).
    let wl = GasState { u: 500.0, ..water() };
    let wr = GasState { u: -500.0, ..water() };
    let sol = RiemannSolution::solve(wl, wr).unwrap();
    assert!(sol.left_is_shock && sol.right_is_shock && sol.u_star.abs() < 1e-9);
    let worst = check_wave_structure(&sol);
    println!("water-water collision: p* = {:.6e}, residual {worst:.2e}", sol.p_star);
    assert!(worst <= TIGHT);
    // Strong expansion of water into tension (p* < 0 allowed while p + p_inf > 0).
    let wl = GasState { u: -300.0, p: 1e5, ..water() };
    let wr = GasState { u: 300.0, p: 1e5, ..water() };
    let sol = RiemannSolution::solve(wl, wr).unwrap();
    assert!(sol.p_star < 0.0 && sol.p_star + 6e8 > 0.0);
    let worst = check_wave_structure(&sol);
    println!("water tension: p* = {:.6e}, residual {worst:.2e}", sol.p_star);
    assert!(worst <= TIGHT);
}
