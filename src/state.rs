//! The structure-of-arrays state of a run: cell-centred thermodynamics at two time
//! levels (start of cycle `0`, Lagrangian/advected `1`) and node velocities.
//! Every array uses the padded layout of [`Grid`].

use crate::grid::Grid;

/// Fields advanced by the solver (single material).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct State {
    pub grid: Grid,
    /// Model time (s).
    pub time: f64,
    /// Completed cycles.
    pub cycle: u64,
    /// Last time step (s); 0 before the first cycle.
    pub dt: f64,
    /// Density at the start of the cycle (kg/m³).
    pub density0: Vec<f64>,
    /// Specific internal energy at the start of the cycle (J/kg).
    pub energy0: Vec<f64>,
    /// Density after the Lagrangian step and during the remap (kg/m³).
    pub density1: Vec<f64>,
    /// Specific internal energy after the Lagrangian step and during the remap (J/kg).
    pub energy1: Vec<f64>,
    /// Pressure (Pa): from the EOS, then the time-centred predictor value.
    pub pressure: Vec<f64>,
    /// Adiabatic sound speed (m/s).
    pub soundspeed: Vec<f64>,
    /// Artificial viscosity (Pa).
    pub viscosity: Vec<f64>,
    /// Node velocity along x at the start of the cycle (m/s).
    pub xvel0: Vec<f64>,
    /// Node velocity along y at the start of the cycle (m/s).
    pub yvel0: Vec<f64>,
    /// Node velocity along x at the end of the Lagrangian step, then remapped (m/s).
    pub xvel1: Vec<f64>,
    /// Node velocity along y at the end of the Lagrangian step, then remapped (m/s).
    pub yvel1: Vec<f64>,
}

impl State {
    /// A zeroed state on `grid`.
    pub fn new(grid: Grid) -> Self {
        let n = grid.len();
        let z = || vec![0.0; n];
        Self {
            grid,
            time: 0.0,
            cycle: 0,
            dt: 0.0,
            density0: z(),
            energy0: z(),
            density1: z(),
            energy1: z(),
            pressure: z(),
            soundspeed: z(),
            viscosity: z(),
            xvel0: z(),
            yvel0: z(),
            xvel1: z(),
            yvel1: z(),
        }
    }

    /// Bytes of state and scratch per cell, for the performance report.
    pub fn bytes_per_cell(&self) -> f64 {
        let arrays = 12.0 + crate::hydro::Workspace::ARRAYS as f64;
        arrays * 8.0 * self.grid.len() as f64 / self.grid.cells() as f64
    }
}
