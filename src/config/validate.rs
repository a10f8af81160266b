//! Range and consistency checks of a parsed scene. Errors are `(key path, message)`.

use super::{BoundaryKind, EosSpec, Scene, StateSpec};

type Check = Result<(), (String, String)>;

/// Largest grid accepted (cells); refused before anything is allocated.
pub const MAX_CELLS: u64 = 200_000_000;

fn fail<T>(key: impl Into<String>, msg: impl Into<String>) -> Result<T, (String, String)> {
    Err((key.into(), msg.into()))
}

fn positive(key: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 { Ok(()) } else { fail(key, format!("value {v} must be a positive finite number")) }
}

fn non_negative(key: &str, v: f64) -> Check {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { fail(key, format!("value {v} must be a finite number ≥ 0")) }
}

fn finite(key: &str, v: &[f64]) -> Check {
    match v.iter().find(|x| !x.is_finite()) {
        Some(x) => fail(key, format!("value {x} must be finite")),
        None => Ok(()),
    }
}

/// Checks everything a scene must satisfy before set-up.
pub fn validate(s: &Scene) -> Check {
    let [nx, ny] = s.grid.cells;
    if nx == 0 || ny == 0 {
        return fail("grid.cells", format!("value [{nx}, {ny}]: the grid is empty; each count must be ≥ 1"));
    }
    if nx.saturating_mul(ny) > MAX_CELLS {
        return fail("grid.cells", format!("value [{nx}, {ny}] asks for {} cells; at most {MAX_CELLS} are allowed", nx.saturating_mul(ny)));
    }
    refuse_beyond_memory(s)?;
    positive("grid.size.0", s.grid.size[0])?;
    positive("grid.size.1", s.grid.size[1])?;
    finite("grid.origin", &s.grid.origin)?;

    let t = &s.time;
    positive("time.end", t.end)?;
    if !(t.cfl > 0.0 && t.cfl < 1.0) {
        return fail("time.cfl", format!("value {} must lie in (0, 1)", t.cfl));
    }
    if !(t.growth.is_finite() && t.growth >= 1.0) {
        return fail("time.growth", format!("value {} must be ≥ 1", t.growth));
    }
    if let Some(v) = t.dt_initial {
        positive("time.dt_initial", v)?;
    }
    if let Some(v) = t.dt_max {
        positive("time.dt_max", v)?;
    }
    non_negative("time.dt_min", t.dt_min)?;
    if !(t.dt_min_relative >= 0.0 && t.dt_min_relative < 1.0) {
        return fail(
            "time.dt_min_relative",
            format!("value {} must be in [0, 1): a fraction of the first time step (0 switches the relative floor off)", t.dt_min_relative),
        );
    }

    let n = &s.numerics;
    non_negative("numerics.viscosity_linear", n.viscosity_linear)?;
    non_negative("numerics.viscosity_quadratic", n.viscosity_quadratic)?;
    non_negative("numerics.hourglass", n.hourglass)?;
    if !(1..=64).contains(&n.init_subsamples) {
        return fail("numerics.init_subsamples", format!("value {} must lie in 1..=64", n.init_subsamples));
    }

    let b = &s.boundary;
    for (axis, lo, hi) in [("x", b.x_low.0, b.x_high.0), ("y", b.y_low.0, b.y_high.0)] {
        let (pl, ph) = (lo == BoundaryKind::Periodic, hi == BoundaryKind::Periodic);
        if pl != ph {
            return fail(
                format!("boundary.{axis}_{}", if pl { "high" } else { "low" }),
                format!("boundary.{axis}_low and boundary.{axis}_high must both be \"periodic\" or neither"),
            );
        }
        for (side, k) in [("low", lo), ("high", hi)] {
            if let BoundaryKind::Velocity(v) = k {
                finite(&format!("boundary.{axis}_{side}.velocity"), &[v])?;
            }
        }
    }

    if s.materials.is_empty() {
        return fail("materials", "at least one [[materials]] entry is needed");
    }
    if s.materials.len() > 7 {
        return fail("materials", format!("{} materials given; at most 7 are supported (plus void)", s.materials.len()));
    }
    for (i, m) in s.materials.iter().enumerate() {
        let key = format!("materials.{i}");
        if m.name.trim().is_empty() {
            return fail(format!("{key}.name"), "a material needs a non-empty name");
        }
        if m.name == super::VOID {
            return fail(format!("{key}.name"), "\"void\" is reserved for empty space; choose another name");
        }
        if let Some(pmin) = m.min_pressure {
            if !(pmin.is_finite() && pmin <= 0.0) {
                return fail(format!("{key}.min_pressure"), format!("value {pmin} must be a finite pressure ≤ 0 (Pa)"));
            }
        }
        if s.materials[..i].iter().any(|o| o.name == m.name) {
            return fail(format!("{key}.name"), format!("value \"{}\" is used by two materials; names must be unique", m.name));
        }
        validate_eos(&format!("{key}.eos"), &m.eos)?;
        if let Some(ps) = &m.porosity {
            crate::porosity::EpsAlpha::try_from(crate::porosity::EpsAlphaSpec {
                porosity: ps.porosity,
                eps_e: ps.eps_e,
                kappa: ps.kappa,
                alpha_x: ps.alpha_x,
                chi: ps.chi,
            })
            .map_err(|e| (format!("{key}.porosity"), e))?;
        }
        if let Some(ss) = &m.strength {
            strength_params(ss).map_err(|e| (format!("{key}.strength"), e))?;
        }
    }

    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    let porous: Vec<&str> = s.materials.iter().filter(|m| m.porosity.is_some()).map(|m| m.name.as_str()).collect();
    validate_state("initial.background", &s.initial.background, &names, &porous)?;
    for (i, r) in s.initial.regions.iter().enumerate() {
        let key = format!("initial.regions.{i}");
        let shapes = [r.rect.is_some(), r.half_plane.is_some(), r.disk.is_some()].iter().filter(|x| **x).count();
        if shapes != 1 {
            return fail(key, format!("a region needs exactly one shape of `rect`, `half_plane`, `disk`; {shapes} given"));
        }
        if let Some(rc) = &r.rect {
            finite(&format!("{key}.rect.x"), &rc.x)?;
            finite(&format!("{key}.rect.y"), &rc.y)?;
            if rc.x[0] >= rc.x[1] || rc.y[0] >= rc.y[1] {
                return fail(format!("{key}.rect"), format!("x = {:?}, y = {:?}: each range needs low < high", rc.x, rc.y));
            }
        }
        if let Some(h) = &r.half_plane {
            finite(&format!("{key}.half_plane.normal"), &h.normal)?;
            finite(&format!("{key}.half_plane.offset"), &[h.offset])?;
            if h.normal == [0.0, 0.0] {
                return fail(format!("{key}.half_plane.normal"), "value [0, 0]: the normal must be non-zero");
            }
        }
        if let Some(d) = &r.disk {
            finite(&format!("{key}.disk.centre"), &d.centre)?;
            positive(&format!("{key}.disk.radius"), d.radius)?;
        }
        validate_state(&format!("{key}.state"), &r.state, &names, &porous)?;
    }
    for (i, d) in s.initial.energy_deposits.iter().enumerate() {
        let key = format!("initial.energy_deposits.{i}");
        non_negative(&format!("{key}.energy"), d.energy)?;
        non_negative(&format!("{key}.radius"), d.radius)?;
        finite(&format!("{key}.centre"), &d.centre)?;
    }

    if let Some(tr) = &s.tracers {
        if let Some([sx, sy]) = tr.spacing {
            positive("tracers.spacing.0", sx)?;
            positive("tracers.spacing.1", sy)?;
        }
        if tr.sample_every == 0 {
            return fail("tracers.sample_every", "value 0 must be ≥ 1 (cycles between samples)");
        }
    }
    let o = &s.output;
    for (i, &tt) in o.times.iter().enumerate() {
        if !(tt.is_finite() && tt >= 0.0 && tt <= t.end) {
            return fail(format!("output.times.{i}"), format!("value {tt} must lie in [0, time.end = {}]", t.end));
        }
    }
    if let Some(v) = o.interval {
        positive("output.interval", v)?;
    }
    if o.crossing_snapshots > 0 && s.mesoscale.is_none() {
        return fail("output.crossing_snapshots", "only planar-impact scenes (with an [impact] table) have a sample for the shock to cross");
    }
    if o.diagnostics_every == 0 {
        return fail("output.diagnostics_every", "value 0 must be ≥ 1");
    }
    let fields = png_fields(s);
    for (i, name) in o.png.iter().enumerate() {
        if !fields.contains(name) {
            return fail(format!("output.png.{i}"), format!("value \"{name}\" is not a cell field of this scene; allowed: {}", fields.join(", ")));
        }
    }
    Ok(())
}

/// The cell fields a run of `s` writes, which `[output] png` may draw (as in
/// `run::write_snapshot`).
pub fn png_fields(s: &Scene) -> Vec<String> {
    let mut f: Vec<String> = ["density", "pressure", "internal_energy", "vx_cell", "vy_cell"].map(String::from).to_vec();
    if !s.is_multi_material() {
        f.push("temperature".into());
        return f;
    }
    if s.materials.iter().any(|m| m.porosity.is_some()) {
        f.push("porosity".into());
    }
    for m in &s.materials {
        for q in ["vfrac", "density", "internal_energy", "pressure", "temperature"] {
            f.push(format!("{q}_{}", m.name));
        }
    }
    f
}

fn validate_state(key: &str, st: &StateSpec, names: &[&str], porous: &[&str]) -> Check {
    if st.material == super::VOID {
        if st.density.is_some() || st.pressure.is_some() || st.internal_energy.is_some() || st.radial_velocity.is_some() || st.velocity != [0.0, 0.0] {
            return fail(key, "a \"void\" state takes no density, pressure, energy or velocity");
        }
        return Ok(());
    }
    if !names.contains(&st.material.as_str()) {
        return fail(format!("{key}.material"), format!("value \"{}\" is not a material; defined: {} (or \"void\")", st.material, names.join(", ")));
    }
    match st.density {
        Some(d) => positive(&format!("{key}.density"), d)?,
        None if porous.contains(&st.material.as_str()) => {}
        None => return fail(key, "give `density` (kg/m³)"),
    }
    match (st.pressure, st.internal_energy) {
        (Some(p), None) => finite(&format!("{key}.pressure"), &[p])?,
        (None, Some(e)) => finite(&format!("{key}.internal_energy"), &[e])?,
        (Some(_), Some(_)) => return fail(key, "give `pressure` or `internal_energy`, not both"),
        (None, None) => return fail(key, "give `pressure` (Pa) or `internal_energy` (J/kg)"),
    }
    finite(&format!("{key}.velocity"), &st.velocity)?;
    if let Some(r) = &st.radial_velocity {
        finite(&format!("{key}.radial_velocity.centre"), &r.centre)?;
        finite(&format!("{key}.radial_velocity.speed"), &[r.speed])?;
        if st.velocity != [0.0, 0.0] {
            return fail(key, "give `velocity` or `radial_velocity`, not both");
        }
    }
    Ok(())
}

fn validate_eos(key: &str, e: &EosSpec) -> Check {
    match e {
        EosSpec::IdealGas { gamma, cv } => {
            if !(gamma.is_finite() && *gamma > 1.0) {
                return fail(format!("{key}.gamma"), format!("value {gamma} must be > 1"));
            }
            positive(&format!("{key}.cv"), *cv)
        }
        EosSpec::StiffenedGas { gamma, p_inf, rho_ref, cv } => {
            if !(gamma.is_finite() && *gamma > 1.0) {
                return fail(format!("{key}.gamma"), format!("value {gamma} must be > 1"));
            }
            non_negative(&format!("{key}.p_inf"), *p_inf)?;
            positive(&format!("{key}.rho_ref"), *rho_ref)?;
            positive(&format!("{key}.cv"), *cv)
        }
        EosSpec::Tillotson { rho0, a, b, bulk_a, bulk_b, e0, alpha, beta, e_iv, e_cv, cv, t0 } => {
            for (k, v) in [("rho0", rho0), ("bulk_a", bulk_a), ("e0", e0), ("cv", cv), ("t0", t0)] {
                positive(&format!("{key}.{k}"), *v)?;
            }
            for (k, v) in [("a", a), ("b", b), ("bulk_b", bulk_b), ("alpha", alpha), ("beta", beta), ("e_iv", e_iv)] {
                non_negative(&format!("{key}.{k}"), *v)?;
            }
            if !(e_cv > e_iv) {
                return fail(format!("{key}.e_cv"), format!("value {e_cv} must exceed e_iv = {e_iv}"));
            }
            Ok(())
        }
        EosSpec::Table { table } => {
            if table.trim().is_empty() {
                return fail(format!("{key}.table"), "give a shipped table name or a table file");
            }
            Ok(())
        }
        EosSpec::MieGruneisen { rho0, c0, s, gamma0, cv, t0 } => {
            for (k, v) in [("rho0", rho0), ("c0", c0), ("cv", cv), ("t0", t0)] {
                positive(&format!("{key}.{k}"), *v)?;
            }
            non_negative(&format!("{key}.s"), *s)?;
            non_negative(&format!("{key}.gamma0"), *gamma0)
        }
    }
}

/// The strength parameters of a spec: the preset, overridden key by key, validated.
pub fn strength_params(ss: &super::StrengthSpec) -> Result<crate::strength::StrengthParams, String> {
    let mut p = match ss.preset.as_deref() {
        None | Some("matrix") => crate::strength::StrengthParams::matrix(ss.melt_temperature.unwrap_or(1373.0)),
        Some("chondrule") => crate::strength::StrengthParams::chondrule(),
        Some(other) => return Err(format!("preset \"{other}\": allowed are \"chondrule\" and \"matrix\"")),
    };
    let set = |slot: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *slot = v;
        }
    };
    set(&mut p.cohesion, ss.cohesion);
    set(&mut p.friction, ss.friction);
    set(&mut p.strength_limit, ss.strength_limit);
    set(&mut p.damaged_cohesion, ss.damaged_cohesion);
    set(&mut p.damaged_friction, ss.damaged_friction);
    set(&mut p.damaged_limit, ss.damaged_limit);
    set(&mut p.poisson, ss.poisson);
    set(&mut p.melt_temperature, ss.melt_temperature);
    set(&mut p.simon_a, ss.simon_a);
    set(&mut p.simon_c, ss.simon_c);
    set(&mut p.softening_xi, ss.softening_xi);
    p.validate()?;
    Ok(p)
}

/// Bytes a run of `s` holds per padded cell, from the layout of the solver's state
/// (state.rs, hydro/*.rs): 32 single-material arrays; per material 12 arrays and a
/// PLIC plane (3 values) per phase, 5 scratch arrays; 4 arrays per porous material,
/// 12 for strength; about 20 values per tracer (one per cell by default); the cell
/// fields of one snapshot. An estimate, within about 20 % of what a run uses.
pub fn bytes_per_cell(s: &Scene) -> f64 {
    let m = s.materials.len() as f64;
    let mut words = 32.0;
    if s.materials.len() > 1 || s.mesoscale.is_some() || s.tracers.is_some() {
        words += 12.0 * m + 3.0 * (m + 1.0) + 5.0;
    }
    words += 4.0 * s.materials.iter().filter(|m| m.porosity.is_some()).count() as f64;
    if s.materials.iter().any(|m| m.strength.is_some()) {
        words += 12.0;
    }
    if s.tracers.is_some() {
        words += 20.0;
    }
    words += 8.0 + 6.0 * m;
    8.0 * words
}

/// Memory of this machine (bytes), where the system tells it.
fn machine_memory() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuses a grid whose state would not fit in this machine's memory, before any
/// of it is allocated.
fn refuse_beyond_memory(s: &Scene) -> Check {
    let [nx, ny] = s.grid.cells;
    let padded = (nx as f64 + 7.0) * (ny as f64 + 7.0);
    let need = padded * bytes_per_cell(s);
    let Some(have) = machine_memory() else { return Ok(()) };
    if need > have {
        let key = if s.mesoscale.is_some() { "resolution" } else { "grid.cells" };
        return fail(
            key,
            format!(
                "{nx} × {ny} cells need about {:.1} GB of memory ({:.0} bytes per cell); this machine has {:.1} GB",
                need / 1e9,
                bytes_per_cell(s),
                have / 1e9
            ),
        );
    }
    Ok(())
}
