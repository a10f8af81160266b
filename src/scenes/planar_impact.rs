//! Planar-impact mesoscale scenes (docs/method.md §3): a scene file with a top-level
//! `[impact]` table describes a flyer plate striking a target of cover plate, sample
//! and buffer plate, all four the same chondrule/matrix mixture, and is expanded here
//! into an ordinary [`Scene`] (materials, plate rectangles, chondrule disks) plus a
//! [`Mesoscale`] record of what was derived.
//!
//! # Geometry (SI: m)
//! The shock runs along +x. The impact plane is x = 0: flyer x ∈ [−L_f, 0], cover
//! [0, L_c], sample [L_c, L_c + L_s], buffer [L_c + L_s, L_c + L_s + L_b]; left of the
//! flyer a void gap of at least [`VOID_CELLS`] cells, so the flyer's rear is a free
//! surface. y ∈ [0, W] with periodic sides: the layout repeats with period W and a
//! disk crossing y = 0 or y = W is painted wrapped on the other side too, so the
//! sides neither reflect waves nor cut chondrules (which would bias the statistics
//! near them). x_low and x_high are outflow boundaries.
//!
//! # Frame
//! By default the target is at rest in the grid and the flyer moves at v_i, as in the
//! paper. With `impact.frame = "symmetric"` every plate moves at −v_i/2 in addition:
//! the impact plane stays near x = 0, both shocks sweep the grid at about U − v_i/2,
//! and the outflow boundary at x_high feeds the buffer's last column in as the target
//! streams out of the way. The physics is the same in any frame; the difference
//! between the two measures what the grid's frame does to the answer.
//!
//! # Derived plate thicknesses
//! Arrival times are estimated in initial-position (Lagrangian) coordinates X from
//! the impact plane, with U the shock speed into the unshocked mixture and c_L = c ρ/ρ_00
//! the Lagrangian sound speed of the shocked state (c its sound speed, ρ/ρ_00 its
//! compression): the shock reaches X at X/U; the release from the flyer's rear leaves it
//! at L_f/U and reaches X at L_f/U + (L_f + X)/c_L.
//! * cover: L_c = [`COVER_DIAMETERS`] × the largest chondrule diameter (the shock
//!   front broadens to about two diameters and must be steady in the sample);
//! * sample: L_s = [`SAMPLE_DIAMETERS`] × the largest diameter;
//! * flyer: the release must reach the sample's far side X_s = L_c + L_s no earlier
//!   than the shock, L_f/U + (L_f + X_s)/c_L ≥ X_s/U, i.e.
//!   L_f ≥ X_s (c_L − U)/(c_L + U); L_f = X_s satisfies it for every c_L > U (true
//!   behind any compressive shock), so no speed estimate is needed;
//! * buffer: a release from its far end (treated as a free surface, although x_high
//!   transmits) must not reach X_s before the end time t_end even for a shock and a
//!   release [`SPEED_MARGIN`] times faster than estimated:
//!   (X_s + L_b)/(mU) + L_b/(m c_L) ≥ t_end, i.e. L_b ≥ (m t_end − X_s/U)/(1/U + 1/c_L),
//!   and at least two largest diameters.
//!
//! # Automatic end time
//! `time.end = "auto"`: t_end = m (L_f/U + (L_f + X_s)/c_L), the arrival of the head
//! of the flyer's release at the sample's far side with the margin m.
//!
//! U and c_L come from the porous Hugoniot ([`crate::analysis::hugoniot`]) of the
//! homogenised mixture, approximated by the matrix solid EOS at the bulk porosity
//! φ_bi = A_mi φ_mi with the matrix ε–α parameters, for the symmetric impact
//! u_p = v_i/2, strength neglected.
//!
//! # Initial state
//! Everything starts at rest (the flyer at v_i) at T = 300 K and the table's reference
//! pressure P_ref (10⁵ Pa for the shipped tables): the solid density ρ_300 solves
//! P(ρ, 300 K) = P_ref on the table's 300 K isotherm (bisection; the table's
//! reference density ρ_ref is stated at T_ref = 298 K, where 300 K would add
//! Γ ρ c_v ΔT ≈ 5 MPa), each material gets the specific internal energy
//! e(ρ_300, 300 K) and the density ρ_300, the matrix the bulk density ρ_300/α_0 (its
//! solid at ρ_300; bulk pressure P_ref/α_0). The energy is given rather than the
//! pressure because set-up would invert P for a porous state at P_s = α_0 P, which is
//! not the 300 K state.

use super::packing::{PackRequest, pack};
use super::solid::initial_solid;
use super::waves::{flyer_for_duration, wave_speeds};
use crate::config::impact::{EndTime, Mesoscale, PlanarImpactSpec, Plate};
use crate::config::{
    Boundaries, BoundaryKind, BoundarySpec, Disk, EosSpec, GridSpec, InitialSpec, MaterialSpec, Rect, RegionSpec, Scene, SceneError, StateSpec, StrengthSpec,
};

/// Void cells left of the flyer (at least; the grid's rounding is added to them).
pub const VOID_CELLS: u64 = 8;
/// Cover thickness in largest chondrule diameters when not given.
pub const COVER_DIAMETERS: f64 = 4.0;
/// Sample thickness in largest chondrule diameters when not given.
pub const SAMPLE_DIAMETERS: f64 = 4.0;
/// Safety factor m on the estimated wave speeds and times (see the module docs).
pub const SPEED_MARGIN: f64 = 1.25;
/// Largest number of chondrules a scene may ask for (checked before placing).
pub const MAX_DISKS: f64 = 1e6;
/// Cells per mean chondrule radius when neither `resolution.cppr` nor
/// `resolution.cell_size` is given.
pub const DEFAULT_CPPR: f64 = 10.0;

fn check_fraction(file: &str, key: &str, v: f64, lo: f64, hi: f64, what: &str) -> Result<(), SceneError> {
    if v.is_finite() && v >= lo && v <= hi { Ok(()) } else { Err(SceneError::at(file, key, format!("value {v} must lie in [{lo}, {hi}] ({what})"))) }
}

fn check_positive(file: &str, key: &str, v: f64, unit: &str) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(SceneError::at(file, key, format!("value {v} must be a positive finite number ({unit})"))) }
}

/// Expands a mesoscale spec into an ordinary scene: places the chondrules, derives
/// the plates and the end time, and builds materials and regions. `base_dir` is where
/// table files resolve.
pub fn expand(spec: &PlanarImpactSpec, file: &str, base_dir: &std::path::Path) -> Result<Scene, SceneError> {
    let err = |key: &str, msg: String| SceneError::at(file, key, msg);
    check_positive(file, "impact.velocity", spec.impact.velocity, "m/s")?;
    let a_mi = spec.sample.matrix_abundance;
    check_fraction(file, "sample.matrix_abundance", a_mi, 0.0, 1.0, "matrix area / total area")?;
    let m = &spec.matrix;
    let porosity = m.porosity_spec();
    if !(m.porosity.is_finite() && (0.0..1.0).contains(&m.porosity)) {
        return Err(err("matrix.porosity", format!("value {}: must lie in [0, 1) (the initial pore volume fraction)", m.porosity)));
    }
    crate::porosity::EpsAlpha::try_from(crate::porosity::EpsAlphaSpec { porosity: m.porosity, eps_e: m.eps_e, kappa: m.kappa, alpha_x: m.alpha_x, chi: m.chi })
        .map_err(|e| err("matrix", e))?;
    let [d_min, d_max] = spec.chondrules.diameter;
    if !(d_min.is_finite() && d_min > 0.0 && d_max.is_finite() && d_max >= d_min) {
        return Err(err("chondrules.diameter", format!("value [{d_min}, {d_max}] must be two positive diameters (m) with d_min ≤ d_max")));
    }
    let mean_radius = 0.25 * (d_min + d_max);
    let (cppr, dx) = match (spec.resolution.cppr, spec.resolution.cell_size) {
        (Some(_), Some(_)) => return Err(err("resolution", "give `cppr` or `cell_size`, not both".into())),
        (Some(c), None) => {
            check_positive(file, "resolution.cppr", c, "cells per mean radius")?;
            (c, mean_radius / c)
        }
        (None, Some(h)) => {
            check_positive(file, "resolution.cell_size", h, "m")?;
            (mean_radius / h, h)
        }
        (None, None) => (DEFAULT_CPPR, mean_radius / DEFAULT_CPPR),
    };
    let width = spec.sample.width;
    check_positive(file, "sample.width", width, "m")?;
    if width < d_max {
        return Err(err(
            "sample.width",
            format!("value {width} m is narrower than the largest chondrule diameter {d_max} m; the periodic layout needs W ≥ d_max"),
        ));
    }
    let given = |key: &str, v: Option<f64>| -> Result<Option<f64>, SceneError> {
        if let Some(t) = v {
            check_positive(file, key, t, "m")?;
        }
        Ok(v)
    };
    let cover_given = given("cover.thickness", spec.cover.thickness)?;
    let sample_given = given("sample.thickness", spec.sample.thickness)?;
    let flyer_given = given("flyer.thickness", spec.flyer.thickness)?;
    let buffer_given = given("buffer.thickness", spec.buffer.thickness)?;
    let l_c = cover_given.unwrap_or(COVER_DIAMETERS * d_max);
    let l_s = sample_given.unwrap_or(SAMPLE_DIAMETERS * d_max);
    let x_s = l_c + l_s;

    // Wave speeds of the homogenised mixture (module docs).
    let matrix_table = crate::eos::library::load(&m.material, base_dir).map_err(|e| err("matrix.material", e.to_string()))?;
    let chondrule_table = crate::eos::library::load(&spec.chondrules.material, base_dir).map_err(|e| err("chondrules.material", e.to_string()))?;
    let phi_b_req = a_mi * m.porosity;
    let (u_s, c_l) = wave_speeds(&matrix_table, phi_b_req, &porosity, spec.impact.velocity, spec.numerics.compaction_thermal_strain)
        .map_err(|e| err("impact.velocity", e))?;
    let l_f = match (flyer_given, spec.sample.shock_duration) {
        (Some(_), Some(_)) => {
            return Err(err("sample.shock_duration", "give `sample.shock_duration` or `flyer.thickness`, not both: the duration sizes the flyer".into()));
        }
        (Some(l), None) => l,
        (None, Some(d)) => {
            check_positive(file, "sample.shock_duration", d, "s")?;
            flyer_for_duration(d, x_s, u_s, c_l)
        }
        (None, None) => x_s,
    };
    let (end_time, end_auto) = match spec.time.end {
        EndTime::Auto => (SPEED_MARGIN * (l_f / u_s + (l_f + x_s) / c_l), true),
        EndTime::Seconds(t) => {
            check_positive(file, "time.end", t, "s, or \"auto\"")?;
            (t, false)
        }
    };
    let l_b = buffer_given.unwrap_or_else(|| ((SPEED_MARGIN * end_time - x_s / u_s) / (1.0 / u_s + 1.0 / c_l)).max(2.0 * d_max));

    // Refuse absurd sizes before allocating anything.
    let length = l_f + x_s + l_b;
    let nx_f = (length / dx).ceil() + VOID_CELLS as f64;
    let ny_f = (width / dx).round().max(1.0);
    let cells = nx_f * ny_f;
    if !(cells <= crate::config::MAX_CELLS as f64) {
        return Err(err(
            "resolution",
            format!("{nx_f:.0} × {ny_f:.0} = {cells:.3e} cells at cell size {dx:.3e} m; at most {} are allowed", crate::config::MAX_CELLS),
        ));
    }
    let mean_area = std::f64::consts::PI / 12.0 * (d_min * d_min + d_min * d_max + d_max * d_max);
    let expected = (1.0 - a_mi) * length * width / mean_area;
    if expected > MAX_DISKS {
        return Err(err("sample.width", format!("the plates would hold about {expected:.3e} chondrules; at most {MAX_DISKS:.0e} are allowed")));
    }
    let (nx, ny) = (nx_f as u64, ny_f as u64);
    let x_hi = x_s + l_b;
    let x_lo = x_hi - nx as f64 * dx;

    let mut plates = vec![
        Plate { name: "flyer", x: [-l_f, 0.0], derived: flyer_given.is_none(), matrix_abundance: 0.0, replaced: 0 },
        Plate { name: "cover", x: [0.0, l_c], derived: cover_given.is_none(), matrix_abundance: 0.0, replaced: 0 },
        Plate { name: "sample", x: [l_c, x_s], derived: sample_given.is_none(), matrix_abundance: 0.0, replaced: 0 },
        Plate { name: "buffer", x: [x_s, x_hi], derived: buffer_given.is_none(), matrix_abundance: 0.0, replaced: 0 },
    ];
    let packing =
        pack(&PackRequest { plates: plates.iter().map(|p| (p.name, p.x)).collect(), width, diameter: [d_min, d_max], matrix_abundance: a_mi, seed: spec.seed })
            .map_err(|e| match e.thin_plate {
                Some(plate) => err(&format!("{plate}.thickness"), e.message),
                None => err("sample.matrix_abundance", e.message),
            })?;
    for (k, p) in plates.iter_mut().enumerate() {
        p.matrix_abundance = packing.matrix_abundance[k];
        p.replaced = packing.replaced[k];
    }
    let a_sample = packing.matrix_abundance[2];

    let melt = if is_serpentine(&m.material) { 1098.0 } else { 1373.0 };
    let strength = |preset: &str, s: &Option<StrengthSpec>, key: &str, melt: Option<f64>| -> Result<StrengthSpec, SceneError> {
        let mut s = s.clone().unwrap_or_default();
        if let Some(p) = &s.preset
            && p != preset
        {
            return Err(err(&format!("{key}.strength.preset"), format!("value \"{p}\": the {key} always uses the \"{preset}\" preset; override single keys")));
        }
        s.preset = Some(preset.into());
        if s.melt_temperature.is_none() {
            s.melt_temperature = melt;
        }
        crate::config::strength_params(&s).map_err(|e| err(&format!("{key}.strength"), e))?;
        Ok(s)
    };
    let materials = vec![
        MaterialSpec {
            name: "matrix".into(),
            eos: EosSpec::Table { table: m.material.clone() },
            min_pressure: None,
            porosity: Some(porosity),
            strength: Some(strength("matrix", &m.strength, "matrix", Some(melt))?),
        },
        MaterialSpec {
            name: "chondrule".into(),
            eos: EosSpec::Table { table: spec.chondrules.material.clone() },
            min_pressure: None,
            porosity: None,
            strength: Some(strength("chondrule", &spec.chondrules.strength, "chondrules", None)?),
        },
    ];
    let (rho_m, e_m) = initial_solid(&matrix_table);
    let (rho_c, e_c) = initial_solid(&chondrule_table);
    let alpha0 = 1.0 / (1.0 - m.porosity);
    let state = |material: &str, v: f64| -> StateSpec {
        let chondrule = material == "chondrule";
        StateSpec {
            material: material.into(),
            density: Some(if chondrule { rho_c } else { rho_m / alpha0 }),
            pressure: None,
            internal_energy: Some(if chondrule { e_c } else { e_m }),
            velocity: [v, 0.0],
            radial_velocity: None,
        }
    };
    let v = spec.impact.velocity;
    let u_frame = spec.impact.frame.velocity(v);
    let void =
        StateSpec { material: crate::config::VOID.into(), density: None, pressure: None, internal_energy: None, velocity: [0.0, 0.0], radial_velocity: None };
    let y_all = [-width, 2.0 * width];
    let mut regions = vec![
        RegionSpec { rect: Some(Rect { x: [-l_f, 0.0], y: y_all }), half_plane: None, disk: None, state: state("matrix", v + u_frame) },
        RegionSpec { rect: Some(Rect { x: [0.0, x_hi], y: y_all }), half_plane: None, disk: None, state: state("matrix", u_frame) },
    ];
    for d in &packing.disks {
        let vel = if d.plate == 0 { v + u_frame } else { u_frame };
        for shift in [-width, 0.0, width] {
            let y = d.centre[1] + shift;
            if y + d.radius < 0.0 || y - d.radius > width {
                continue;
            }
            regions.push(RegionSpec {
                rect: None,
                half_plane: None,
                disk: Some(Disk { centre: [d.centre[0], y], radius: d.radius }),
                state: state("chondrule", vel),
            });
        }
    }

    let mut output = spec.output.clone();
    // Snapshots while the front crosses the sample, at the expected times.
    let n = output.crossing_snapshots;
    let (t_in, t_out) = (l_c / u_s, x_s / u_s);
    let crossing = (1..=n).map(|k| t_in + (t_out - t_in) * k as f64 / (n as f64 + 1.0)).filter(|&t| t < end_time);
    output.times.extend(crossing);
    let phi_bi = a_sample * m.porosity;
    let meso = Mesoscale {
        plates,
        width,
        disks: packing.disks,
        matrix_abundance_requested: a_mi,
        matrix_abundance: a_sample,
        matrix_porosity: m.porosity,
        bulk_porosity: phi_bi,
        cppr,
        cell_size: dx,
        velocity: v,
        frame_velocity: u_frame,
        shock_speed: u_s,
        release_speed: c_l,
        end_time,
        end_time_auto: end_auto,
        tracers: spec.tracers.clone(),
        seed: spec.seed,
    };
    Ok(Scene {
        base_dir: base_dir.to_path_buf(),
        title: if spec.title.is_empty() { format!("Planar impact at {v} m/s, A_mi = {a_mi}, φ_mi = {}", m.porosity) } else { spec.title.clone() },
        grid: GridSpec { cells: [nx, ny], size: [x_hi - x_lo, width], origin: [x_lo, 0.0] },
        time: spec.time.with_end(end_time),
        numerics: spec.numerics.clone(),
        boundary: Boundaries {
            x_low: BoundarySpec(BoundaryKind::Outflow),
            x_high: BoundarySpec(BoundaryKind::Outflow),
            y_low: BoundarySpec(BoundaryKind::Periodic),
            y_high: BoundarySpec(BoundaryKind::Periodic),
        },
        materials,
        initial: InitialSpec { background: void, regions, energy_deposits: Vec::new() },
        output,
        tracers: Some(spec.tracers.clone()),
        mesoscale: Some(meso),
    })
}

/// Whether a matrix table (a shipped name or a file path) is serpentine, whose melt
/// temperature at zero pressure is 1098 K instead of dunite's 1373 K: the name, or
/// the file name, starts with "serp" (any case). Other solids set
/// `matrix.strength.melt_temperature`.
fn is_serpentine(table: &str) -> bool {
    let stem = std::path::Path::new(table).file_name().map_or(table.into(), |f| f.to_string_lossy().to_lowercase());
    stem.starts_with("serp")
}
