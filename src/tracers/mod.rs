//! Lagrangian tracers (docs/method.md §4, docs/physics.md §6): points that follow the
//! material they were placed in and record its pressure, temperature and porosity.
//!
//! Each tracer is bound to one material. It moves either with the bilinearly
//! interpolated node velocity (`velocity`, docs/physics.md §6.1), or with the volume
//! fluxes of its own material through the faces of its cell (`material`, the
//! material-flux method of Davison, Collins & Bland 2016, docs/physics.md §6.2), which
//! keeps it inside its material where the node velocity of a mixed cell would carry
//! it out. Peaks are updated every step; histories are sampled by the run loop.
//!
//! The tracers are a solver stage (`tracers`, after the remap), present only when
//! a scene asks for them.

mod motion;

pub use motion::{Flow, Motion};

use crate::grid::Grid;
use crate::hydro::materials::{ABSENT_FRACTION, F_EPS, MaterialState};
use rayon::prelude::*;

/// Which pressure and temperature a tracer records.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Record {
    /// Its own material's P_m and T_m in its cell (the default).
    #[default]
    Material,
    /// The cell's: the partial pressure Σ f_n P_n and the volume-fraction mean
    /// temperature Σ f_n T_n / Σ f_n over the materials present, as iSALE-like codes
    /// record their tracers (SALEc-2D `tracer.c`).
    Cell,
}

/// The tracer set, structure of arrays; index = tracer id.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Tracers {
    pub motion: Motion,
    /// What the tracers record (see [`Record`]).
    #[serde(default)]
    pub record: Record,
    /// Add the cell's artificial viscosity q to the recorded pressure.
    #[serde(default)]
    pub record_viscosity: bool,
    /// Position (m).
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Material index the tracer is bound to.
    pub material: Vec<u16>,
    /// Plate it started in (index into the scene's plate names; 0 when the scene has
    /// no plates).
    pub plate: Vec<u8>,
    /// Initial position (m).
    pub x0: Vec<f64>,
    pub y0: Vec<f64>,
    /// Mass the tracer stands for (kg per metre of depth): its material's mass in
    /// the area it was placed for.
    pub mass: Vec<f64>,
    /// Initial and current volume (m² per metre of depth): mass over its material's
    /// current bulk density in the tracer's cell.
    pub volume0: Vec<f64>,
    pub volume: Vec<f64>,
    /// Pressure (Pa), temperature (K) and porosity of the tracer's own material in
    /// its cell at the last step (NaN while the cell holds none of it).
    pub pressure: Vec<f64>,
    pub temperature: Vec<f64>,
    pub porosity: Vec<f64>,
    /// Peak pressure (Pa) and temperature (K) over the run, and the model times (s)
    /// at which they were reached.
    pub peak_pressure: Vec<f64>,
    pub peak_pressure_time: Vec<f64>,
    pub peak_temperature: Vec<f64>,
    pub peak_temperature_time: Vec<f64>,
}

impl Tracers {
    /// One tracer at the centre of every cell (`spacing` None) or on a regular
    /// lattice of the given spacing (m) starting half a spacing from the domain
    /// corner, bound to the material with the largest volume fraction at that point's
    /// cell; none in void. `plate_of(x, y)` names the plate of a starting point.
    pub fn place(g: &Grid, mats: &MaterialState, spacing: Option<[f64; 2]>, motion: Motion, plate_of: impl Fn(f64, f64) -> u8) -> Self {
        let [sx, sy] = spacing.unwrap_or([g.dx, g.dy]);
        let (nx, ny) = (((g.nx as f64 * g.dx) / sx).floor() as usize, ((g.ny as f64 * g.dy) / sy).floor() as usize);
        let mut t = Tracers::empty(motion);
        for jj in 0..ny {
            for ii in 0..nx {
                let (x, y) = (g.x0 + (ii as f64 + 0.5) * sx, g.y0 + (jj as f64 + 0.5) * sy);
                let Some(k) = cell_of(g, x, y) else { continue };
                let Some(m) = dominant_material(mats, k) else { continue };
                let volume = sx * sy * mats.volume_fraction(m)[k];
                let state = own_state(mats, m, k);
                t.push(x, y, m as u16, plate_of(x, y), mats.density(m)[k] * volume, volume, state);
            }
        }
        t
    }

    fn empty(motion: Motion) -> Self {
        let v = Vec::new;
        Tracers {
            motion,
            record: Record::Material,
            record_viscosity: false,
            x: v(),
            y: v(),
            material: Vec::new(),
            plate: Vec::new(),
            x0: v(),
            y0: v(),
            mass: v(),
            volume0: v(),
            volume: v(),
            pressure: v(),
            temperature: v(),
            porosity: v(),
            peak_pressure: v(),
            peak_pressure_time: v(),
            peak_temperature: v(),
            peak_temperature_time: v(),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, x: f64, y: f64, m: u16, plate: u8, mass: f64, volume: f64, (p, t, phi): (f64, f64, f64)) {
        self.x.push(x);
        self.y.push(y);
        self.x0.push(x);
        self.y0.push(y);
        self.material.push(m);
        self.plate.push(plate);
        self.mass.push(mass);
        self.volume0.push(volume);
        self.volume.push(volume);
        self.pressure.push(p);
        self.temperature.push(t);
        self.porosity.push(phi);
        self.peak_pressure.push(p);
        self.peak_pressure_time.push(0.0);
        self.peak_temperature.push(t);
        self.peak_temperature_time.push(0.0);
    }

    /// Number of tracers.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Bytes held by the tracer arrays.
    pub fn memory_bytes(&self) -> usize {
        let f64s = [&self.x, &self.y, &self.x0, &self.y0, &self.mass, &self.volume0, &self.volume, &self.pressure, &self.temperature, &self.porosity]
            .iter()
            .chain([&self.peak_pressure, &self.peak_pressure_time, &self.peak_temperature, &self.peak_temperature_time].iter())
            .map(|a| a.capacity() * 8)
            .sum::<usize>();
        f64s + self.material.capacity() * 2 + self.plate.capacity()
    }

    /// Stage `tracers`: moves every tracer over the step just taken (`flow`), then
    /// reads its material's state at the new position and updates the peaks at
    /// model time `time`.
    pub fn advance(&mut self, g: &Grid, flow: &Flow, mats: &MaterialState, time: f64) {
        self.move_and_observe(g, flow, mats, time, None, |m, k| own_state(mats, m, k));
    }

    /// As [`Tracers::advance`], for the solver's own tracers: it observes the level-0
    /// pressure and temperature the solver has just computed for the next cycle
    /// (`MaterialState::p`, `t`), instead of looking the EOS up again.
    /// `cell_pressure` is the cells' partial pressure of that EOS and `q` the cells'
    /// artificial viscosity of the same state (read only as [`Tracers::record`] and
    /// [`Tracers::record_viscosity`] ask).
    ///
    /// With `exact` (the cycle's exact window, `skip_quiescent`) only the tracers in
    /// its cells move and observe: the others sit in quiet cells, where neither
    /// happens to change anything.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance_cached(
        &mut self,
        g: &Grid,
        flow: &Flow,
        mats: &MaterialState,
        time: f64,
        cell_pressure: &[f64],
        q: Option<&[f64]>,
        exact: Option<crate::grid::Cells>,
    ) {
        match (self.record, q) {
            (Record::Material, None) => self.move_and_observe(g, flow, mats, time, exact, |m, k| cached_state(mats, m, k)),
            (Record::Material, Some(q)) => self.move_and_observe(g, flow, mats, time, exact, |m, k| {
                let (p, t, phi) = cached_state(mats, m, k);
                (p + q[k], t, phi)
            }),
            (Record::Cell, q) => self.move_and_observe(g, flow, mats, time, exact, |m, k| {
                let (_, _, phi) = cached_state(mats, m, k);
                (cell_pressure[k] + q.map_or(0.0, |q| q[k]), cell_temperature(mats, k), phi)
            }),
        }
    }

    /// Each tracer in one pass: its move, then its own material's state in the cell
    /// the move ended in (found on the way), its current volume and its peaks.
    fn move_and_observe(
        &mut self,
        g: &Grid,
        flow: &Flow,
        mats: &MaterialState,
        time: f64,
        exact: Option<crate::grid::Cells>,
        state: impl Fn(usize, usize) -> (f64, f64, f64) + Sync,
    ) {
        let motion = self.motion;
        let place = (self.x.par_chunks_mut(CHUNK), self.y.par_chunks_mut(CHUNK), self.material.par_chunks(CHUNK), self.mass.par_chunks(CHUNK));
        let current = (
            self.pressure.par_chunks_mut(CHUNK),
            self.temperature.par_chunks_mut(CHUNK),
            self.porosity.par_chunks_mut(CHUNK),
            self.volume.par_chunks_mut(CHUNK),
        );
        let peaks = (
            self.peak_pressure.par_chunks_mut(CHUNK),
            self.peak_pressure_time.par_chunks_mut(CHUNK),
            self.peak_temperature.par_chunks_mut(CHUNK),
            self.peak_temperature_time.par_chunks_mut(CHUNK),
        );
        let chunks = (place.into_par_iter(), current.into_par_iter(), peaks.into_par_iter());
        chunks.into_par_iter().for_each(|((x, y, material, mass), (p, t, phi, vol), (pp, ppt, pt, ptt))| {
            for n in 0..x.len() {
                if let Some(((i0, i1), (j0, j1))) = exact
                    && motion::cell_ij(g, x[n], y[n]).is_none_or(|(i, j)| i < i0 || i > i1 || j < j0 || j > j1)
                {
                    continue;
                }
                let m = material[n] as usize;
                let (nx, ny, cell) = match motion {
                    Motion::Velocity => {
                        let (nx, ny) = flow.by_velocity(g, x[n], y[n]);
                        (nx, ny, motion::cell_ij(g, nx, ny))
                    }
                    Motion::Material => flow.by_material_flux_in_cell(g, mats, m, x[n], y[n]),
                };
                (x[n], y[n]) = (nx, ny);
                let Some(k) = cell.map(|(i, j)| g.c(i, j)).filter(|&k| mats.volume_fraction(m)[k] >= ABSENT_FRACTION) else {
                    (p[n], t[n], phi[n]) = (f64::NAN, f64::NAN, f64::NAN);
                    continue;
                };
                (p[n], t[n], phi[n]) = state(m, k);
                vol[n] = mass[n] / mats.density(m)[k];
                if p[n] > pp[n] {
                    (pp[n], ppt[n]) = (p[n], time);
                }
                if t[n] > pt[n] {
                    (pt[n], ptt[n]) = (t[n], time);
                }
            }
        });
    }

    /// Share of tracers in a cell that holds none of their material.
    pub fn outside_own_material(&self, g: &Grid, mats: &MaterialState) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let out =
            (0..self.len()).filter(|&n| cell_of(g, self.x[n], self.y[n]).is_none_or(|k| mats.volume_fraction(self.material[n] as usize)[k] <= F_EPS)).count();
        out as f64 / self.len() as f64
    }
}

/// Index of the interior cell holding (x, y), None outside the domain.
pub fn cell_of(g: &Grid, x: f64, y: f64) -> Option<usize> {
    motion::cell_ij(g, x, y).map(|(i, j)| g.c(i, j))
}

/// Tracers per parallel task: the per-tracer work is a few hundred instructions,
/// too little to split further.
const CHUNK: usize = 1024;

fn dominant_material(mats: &MaterialState, k: usize) -> Option<usize> {
    (0..mats.count())
        .filter(|&m| mats.volume_fraction(m)[k] > F_EPS)
        .max_by(|&a, &b| mats.volume_fraction(a)[k].total_cmp(&mats.volume_fraction(b)[k]).then(b.cmp(&a)))
}

/// (P, T, porosity) of material `m` in cell `k` (porosity 0 if non-porous).
/// The pressure and temperature cached by the level-0 EOS (`MaterialState::eos`):
/// the same values as [`own_state`].
fn cached_state(mats: &MaterialState, m: usize, k: usize) -> (f64, f64, f64) {
    (mats.pressure(m)[k], mats.temperature(m)[k], 1.0 - 1.0 / mats.distension(m, k))
}

/// The volume-fraction mean temperature (K) of the materials present in cell `k`
/// (level-0 cache), for [`Record::Cell`].
fn cell_temperature(mats: &MaterialState, k: usize) -> f64 {
    let (mut ft, mut f) = (0.0, 0.0);
    for m in 0..mats.count() {
        let vf = mats.volume_fraction(m)[k];
        if vf > F_EPS {
            ft += vf * mats.temperature(m)[k];
            f += vf;
        }
    }
    if f > 0.0 { ft / f } else { f64::NAN }
}

fn own_state(mats: &MaterialState, m: usize, k: usize) -> (f64, f64, f64) {
    (mats.material_pressure(m, k), mats.material_temperature(m, k), 1.0 - 1.0 / mats.distension(m, k))
}
