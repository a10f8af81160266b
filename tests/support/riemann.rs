//! Exact Riemann solver for the 1-D Euler equations with ideal-gas and
//! stiffened-gas equations of state, used as a reference in integration tests.
//!
//! EOS of each side: `p = (gamma - 1) rho e - gamma p_inf` (ideal gas when
//! `p_inf = 0`), sound speed `c^2 = gamma (p + p_inf) / rho`.
//!
//! Method (Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
//! ch. 4): in terms of the shifted pressure `pbar = p + p_inf` a stiffened gas
//! has exactly the ideal-gas Hugoniot and isentrope, so each side's wave curve
//! is the ideal-gas one written in its own shifted pressure. The star pressure
//! is the root of `g(p) = f_L(p) + f_R(p) + (u_R - u_L)`, found by a bracketed
//! (safeguarded) Newton iteration. Left and right states may carry different
//! `gamma` and `p_inf`.
//!
//! Include from an integration test with
//! `#[path = "support/riemann.rs"] mod riemann;`.
#![allow(dead_code)]

/// A uniform primitive state plus its EOS parameters.
#[derive(Clone, Copy, Debug)]
pub struct GasState {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
    pub gamma: f64,
    pub p_inf: f64,
}

impl GasState {
    /// Shifted pressure `p + p_inf`.
    pub fn pbar(&self) -> f64 {
        self.p + self.p_inf
    }

    /// Sound speed `sqrt(gamma (p + p_inf) / rho)`.
    pub fn sound_speed(&self) -> f64 {
        (self.gamma * self.pbar() / self.rho).sqrt()
    }

    /// Specific internal energy from the stiffened-gas EOS.
    pub fn internal_energy(&self) -> f64 {
        specific_internal_energy(self.rho, self.p, self.gamma, self.p_inf)
    }
}

/// Specific internal energy `e = (p + gamma p_inf) / ((gamma - 1) rho)`.
pub fn specific_internal_energy(rho: f64, p: f64, gamma: f64, p_inf: f64) -> f64 {
    (p + gamma * p_inf) / ((gamma - 1.0) * rho)
}

/// The exact solution sampled at one similarity coordinate.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
    /// Specific internal energy, consistent with the EOS of the side the point lies on.
    pub e: f64,
    /// True if the point lies left of the contact discontinuity.
    pub left_material: bool,
}

/// Full description of the self-similar solution of one Riemann problem.
#[derive(Clone, Debug)]
pub struct RiemannSolution {
    pub p_star: f64,
    pub u_star: f64,
    pub rho_star_left: f64,
    pub rho_star_right: f64,
    /// Initial states.
    pub left: GasState,
    pub right: GasState,
    /// True if the left (right) wave is a shock, false if a rarefaction.
    pub left_is_shock: bool,
    pub right_is_shock: bool,
    /// Left wave: shock speed, or rarefaction head speed `u_L - c_L`.
    pub left_head: f64,
    /// Left wave: equal to `left_head` for a shock, rarefaction tail `u* - c*_L` otherwise.
    pub left_tail: f64,
    /// Right wave: shock speed, or rarefaction head speed `u_R + c_R`.
    pub right_head: f64,
    /// Right wave: equal to `right_head` for a shock, rarefaction tail `u* + c*_R` otherwise.
    pub right_tail: f64,
    /// Sound speeds in the two star regions.
    pub c_star_left: f64,
    pub c_star_right: f64,
    /// Number of root-finding iterations used.
    pub iterations: usize,
}

/// Value and derivative of one side's wave curve `f_K(p)`.
fn wave_curve(p: f64, s: &GasState) -> (f64, f64) {
    let g = s.gamma;
    let pk = s.pbar();
    let pb = p + s.p_inf;
    if p > s.p {
        // Shock branch (Rankine-Hugoniot).
        let a = 2.0 / ((g + 1.0) * s.rho);
        let b = (g - 1.0) / (g + 1.0) * pk;
        let q = (a / (pb + b)).sqrt();
        let f = (p - s.p) * q;
        let df = q * (1.0 - 0.5 * (p - s.p) / (pb + b));
        (f, df)
    } else {
        // Rarefaction branch (isentrope + Riemann invariant).
        let c = s.sound_speed();
        let ratio = (pb / pk).max(0.0);
        let z = (g - 1.0) / (2.0 * g);
        let f = 2.0 * c / (g - 1.0) * (ratio.powf(z) - 1.0);
        let df = if ratio > 0.0 { ratio.powf(-(g + 1.0) / (2.0 * g)) / (s.rho * c) } else { f64::INFINITY };
        (f, df)
    }
}

fn validate(s: &GasState, side: &str) -> Result<(), String> {
    let finite = s.rho.is_finite() && s.u.is_finite() && s.p.is_finite() && s.gamma.is_finite() && s.p_inf.is_finite();
    if !finite {
        return Err(format!("{side} state has non-finite entries: {s:?}"));
    }
    if s.rho <= 0.0 {
        return Err(format!("{side} state has non-positive density: {s:?}"));
    }
    if s.gamma <= 1.0 {
        return Err(format!("{side} state has gamma <= 1: {s:?}"));
    }
    if s.p_inf < 0.0 {
        return Err(format!("{side} state has negative p_inf: {s:?}"));
    }
    if s.pbar() <= 0.0 {
        return Err(format!("{side} state has p + p_inf <= 0: {s:?}"));
    }
    Ok(())
}

impl RiemannSolution {
    /// Solve the Riemann problem with initial data `left` (x < x0) and `right` (x > x0).
    ///
    /// Returns `Err` for invalid input or if the data generate a vacuum (or, for
    /// stiffened gases, would drive a side's shifted pressure to zero).
    pub fn solve(left: GasState, right: GasState) -> Result<Self, String> {
        validate(&left, "left")?;
        validate(&right, "right")?;
        let du = right.u - left.u;
        let g = |p: f64| {
            let (fl, dfl) = wave_curve(p, &left);
            let (fr, dfr) = wave_curve(p, &right);
            (fl + fr + du, dfl + dfr)
        };

        // Lowest admissible star pressure: the shifted pressure of the side with
        // the smaller p_inf reaches zero there (vacuum / cavitation limit).
        let p_min = -left.p_inf.min(right.p_inf);
        let (g_min, _) = g(p_min);
        if g_min >= 0.0 {
            return Err(format!(
                "vacuum is generated (pressure-positivity condition violated): \
                 g(p_min = {p_min:e}) = {g_min:e} >= 0; left = {left:?}, right = {right:?}"
            ));
        }
        // Upper bracket: g grows like sqrt(p) on the shock branches.
        let mut hi = left.p.max(right.p);
        let mut g_hi = g(hi).0;
        let mut guard = 0;
        while g_hi <= 0.0 {
            hi = p_min + 4.0 * (hi - p_min);
            g_hi = g(hi).0;
            guard += 1;
            if guard > 400 || !hi.is_finite() {
                return Err("failed to bracket the star pressure".to_string());
            }
        }
        let mut lo = p_min;
        if g_hi == 0.0 {
            return Self::build(left, right, hi, 0);
        }

        // Initial guesses (Toro sec. 4.3.2, written in shifted pressures where
        // the construction is exact), keep the one with the smallest residual.
        let cl = left.sound_speed();
        let cr = right.sound_speed();
        let mut candidates: Vec<f64> = Vec::with_capacity(4);
        let p_pv = 0.5 * (left.p + right.p) - 0.125 * du * (left.rho + right.rho) * (cl + cr);
        candidates.push(p_pv);
        candidates.push(0.5 * (left.p + right.p));
        if left.gamma == right.gamma && left.p_inf == right.p_inf {
            // Two-rarefaction approximation (exact for two rarefactions).
            let gm = left.gamma;
            let z = (gm - 1.0) / (2.0 * gm);
            let num = cl + cr - 0.5 * (gm - 1.0) * du;
            if num > 0.0 {
                let den = cl / left.pbar().powf(z) + cr / right.pbar().powf(z);
                candidates.push((num / den).powf(1.0 / z) - left.p_inf);
            }
        }
        {
            // Two-shock approximation using the PVRS value as the linearisation point.
            let p0 = p_pv.max(p_min + 1e-8 * (left.pbar() + right.pbar()));
            let gk = |s: &GasState| {
                let a = 2.0 / ((s.gamma + 1.0) * s.rho);
                let b = (s.gamma - 1.0) / (s.gamma + 1.0) * s.pbar();
                (a / (p0 + s.p_inf + b)).sqrt()
            };
            let (gl, gr) = (gk(&left), gk(&right));
            candidates.push((gl * left.p + gr * right.p - du) / (gl + gr));
        }
        let mut p = f64::NAN;
        let mut best = f64::INFINITY;
        for &c in &candidates {
            if c.is_finite() && c > lo && c < hi {
                let r = g(c).0.abs();
                if r < best {
                    best = r;
                    p = c;
                }
            }
        }
        if !p.is_finite() {
            p = 0.5 * (lo + hi);
        }

        // Safeguarded Newton iteration. g is increasing and concave, so from the
        // left of the root Newton converges monotonically; any step that leaves
        // the bracket is replaced by bisection.
        let scale = |x: f64| (x - p_min).abs().max(1e-300);
        let mut iterations = 0;
        let max_iter = 300;
        loop {
            iterations += 1;
            let (gv, dg) = g(p);
            if gv == 0.0 {
                break;
            }
            if gv < 0.0 {
                lo = p;
            } else {
                hi = p;
            }
            let mut p_new = if dg.is_finite() && dg > 0.0 { p - gv / dg } else { f64::NAN };
            // A step below the resolution of p (p_new == p) means convergence;
            // otherwise a step leaving the open bracket is replaced by bisection.
            if !((p_new > lo && p_new < hi) || p_new == p) {
                p_new = 0.5 * (lo + hi);
            }
            let change = (p_new - p).abs();
            p = p_new;
            if change <= 1e-15 * scale(p) || (hi - lo) <= 4.0 * f64::EPSILON * scale(hi) {
                break;
            }
            if iterations >= max_iter {
                return Err(format!("star-pressure iteration did not converge in {max_iter} iterations (p = {p:e})"));
            }
        }
        Self::build(left, right, p, iterations)
    }

    /// Construct the full wave structure from the converged star pressure.
    fn build(left: GasState, right: GasState, p_star: f64, iterations: usize) -> Result<Self, String> {
        let (fl, _) = wave_curve(p_star, &left);
        let (fr, _) = wave_curve(p_star, &right);
        let u_star = 0.5 * (left.u + right.u) + 0.5 * (fr - fl);

        let star_side = |s: &GasState| -> (bool, f64, f64) {
            // (is_shock, rho_star, c_star)
            let g = s.gamma;
            let ratio = (p_star + s.p_inf) / s.pbar();
            let gr = (g - 1.0) / (g + 1.0);
            if p_star > s.p {
                let rho = s.rho * (ratio + gr) / (gr * ratio + 1.0);
                let c = (g * (p_star + s.p_inf) / rho).sqrt();
                (true, rho, c)
            } else {
                let rho = s.rho * ratio.max(0.0).powf(1.0 / g);
                let c = s.sound_speed() * ratio.max(0.0).powf((g - 1.0) / (2.0 * g));
                (false, rho, c)
            }
        };
        let (left_is_shock, rho_star_left, c_star_left) = star_side(&left);
        let (right_is_shock, rho_star_right, c_star_right) = star_side(&right);

        let shock_mach = |s: &GasState| {
            let g = s.gamma;
            let ratio = (p_star + s.p_inf) / s.pbar();
            ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt()
        };
        let (left_head, left_tail) = if left_is_shock {
            let s = left.u - left.sound_speed() * shock_mach(&left);
            (s, s)
        } else {
            (left.u - left.sound_speed(), u_star - c_star_left)
        };
        let (right_head, right_tail) = if right_is_shock {
            let s = right.u + right.sound_speed() * shock_mach(&right);
            (s, s)
        } else {
            (right.u + right.sound_speed(), u_star + c_star_right)
        };

        let sol = RiemannSolution {
            p_star,
            u_star,
            rho_star_left,
            rho_star_right,
            left,
            right,
            left_is_shock,
            right_is_shock,
            left_head,
            left_tail,
            right_head,
            right_tail,
            c_star_left,
            c_star_right,
            iterations,
        };
        let all_finite = [p_star, u_star, rho_star_left, rho_star_right, left_head, left_tail, right_head, right_tail].iter().all(|v| v.is_finite());
        if !all_finite {
            return Err(format!("non-finite star state: {sol:?}"));
        }
        Ok(sol)
    }

    /// Sample the solution at similarity coordinate `xi = (x - x0) / t`.
    pub fn sample(&self, xi: f64) -> Sample {
        let mk = |rho: f64, u: f64, p: f64, s: &GasState, left_material: bool| Sample {
            rho,
            u,
            p,
            e: specific_internal_energy(rho, p, s.gamma, s.p_inf),
            left_material,
        };
        if xi <= self.u_star {
            let s = &self.left;
            if self.left_is_shock {
                if xi < self.left_head { mk(s.rho, s.u, s.p, s, true) } else { mk(self.rho_star_left, self.u_star, self.p_star, s, true) }
            } else if xi < self.left_head {
                mk(s.rho, s.u, s.p, s, true)
            } else if xi >= self.left_tail {
                mk(self.rho_star_left, self.u_star, self.p_star, s, true)
            } else {
                // Inside the left rarefaction fan.
                let g = s.gamma;
                let c = s.sound_speed();
                let w = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c) * (s.u - xi);
                let w = w.max(0.0);
                let rho = s.rho * w.powf(2.0 / (g - 1.0));
                let u = 2.0 / (g + 1.0) * (c + 0.5 * (g - 1.0) * s.u + xi);
                let p = s.pbar() * w.powf(2.0 * g / (g - 1.0)) - s.p_inf;
                mk(rho, u, p, s, true)
            }
        } else {
            let s = &self.right;
            if self.right_is_shock {
                if xi > self.right_head { mk(s.rho, s.u, s.p, s, false) } else { mk(self.rho_star_right, self.u_star, self.p_star, s, false) }
            } else if xi > self.right_head {
                mk(s.rho, s.u, s.p, s, false)
            } else if xi <= self.right_tail {
                mk(self.rho_star_right, self.u_star, self.p_star, s, false)
            } else {
                // Inside the right rarefaction fan.
                let g = s.gamma;
                let c = s.sound_speed();
                let w = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * c) * (s.u - xi);
                let w = w.max(0.0);
                let rho = s.rho * w.powf(2.0 / (g - 1.0));
                let u = 2.0 / (g + 1.0) * (-c + 0.5 * (g - 1.0) * s.u + xi);
                let p = s.pbar() * w.powf(2.0 * g / (g - 1.0)) - s.p_inf;
                mk(rho, u, p, s, false)
            }
        }
    }

    /// Speed of the contact discontinuity (`u*`).
    pub fn contact_speed(&self) -> f64 {
        self.u_star
    }

    /// (leftmost, rightmost) wave speeds: shock speed or rarefaction head on each side.
    pub fn shock_or_head_speeds(&self) -> (f64, f64) {
        (self.left_head, self.right_head)
    }

    /// Left shock speed, or `None` if the left wave is a rarefaction.
    pub fn left_shock_speed(&self) -> Option<f64> {
        self.left_is_shock.then_some(self.left_head)
    }

    /// Right shock speed, or `None` if the right wave is a rarefaction.
    pub fn right_shock_speed(&self) -> Option<f64> {
        self.right_is_shock.then_some(self.right_head)
    }

    /// Similarity speeds at which the solution is discontinuous or has a kink,
    /// sorted ascending (shock / fan head and tail / contact).
    pub fn breakpoint_speeds(&self) -> Vec<f64> {
        let mut v = vec![self.left_head];
        if !self.left_is_shock {
            v.push(self.left_tail);
        }
        v.push(self.u_star);
        if !self.right_is_shock {
            v.push(self.right_tail);
        }
        v.push(self.right_head);
        v.sort_by(|a, b| a.total_cmp(b));
        v
    }

    /// Sample at position `x` and time `t` for a discontinuity initially at `x0`.
    /// For `t <= 0` the initial data are returned.
    pub fn sample_at(&self, x: f64, x0: f64, t: f64) -> Sample {
        if t > 0.0 {
            self.sample((x - x0) / t)
        } else {
            let (s, left_material) = if x <= x0 { (&self.left, true) } else { (&self.right, false) };
            Sample { rho: s.rho, u: s.u, p: s.p, e: s.internal_energy(), left_material }
        }
    }
}

/// Number of sub-samples per piece used by [`cell_averaged_density`].
pub const SUBSAMPLES_PER_CELL: usize = 64;

/// Cell-averaged exact density on cells `[x_i, x_i + dx]` at time `t`, for a
/// discontinuity initially at `x0`.
///
/// Each cell is split at the wave positions `x0 + S t` (so constant states are
/// integrated exactly and jumps never fall inside a sub-sample), and every
/// piece is averaged with `SUBSAMPLES_PER_CELL` midpoint sub-samples (only the
/// smooth rarefaction fans carry any quadrature error, O((dx/64)^2)).
pub fn cell_averaged_density(sol: &RiemannSolution, x0: f64, t: f64, cell_left_edges: &[f64], dx: f64) -> Vec<f64> {
    let breaks: Vec<f64> = if t > 0.0 { sol.breakpoint_speeds().iter().map(|s| x0 + s * t).collect() } else { vec![x0] };
    let n = SUBSAMPLES_PER_CELL;
    let mut edges: Vec<f64> = Vec::with_capacity(breaks.len() + 2);
    cell_left_edges
        .iter()
        .map(|&xl| {
            let xr = xl + dx;
            edges.clear();
            edges.push(xl);
            edges.extend(breaks.iter().copied().filter(|&b| b > xl && b < xr));
            edges.push(xr);
            let mut integral = 0.0;
            for w in edges.windows(2) {
                let (a, b) = (w[0], w[1]);
                let h = (b - a) / n as f64;
                if h <= 0.0 {
                    continue;
                }
                let mut sum = 0.0;
                for k in 0..n {
                    let x = a + (k as f64 + 0.5) * h;
                    sum += sol.sample_at(x, x0, t).rho;
                }
                integral += sum * h;
            }
            integral / dx
        })
        .collect()
}
