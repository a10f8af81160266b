//! The bulk shock pressure as the paper measures it: from the cell pressure field,
//! not from tracers. The shock runs along +x, so the paper's "rows" of cells across
//! the shock are our columns (fixed x, all y).
//!
//! # Rules
//! * A snapshot counts while the shock front is inside the sample (the front at the
//!   largest x whose column-mean pressure reaches the threshold P_thr lies within
//!   the sample's initial extent, ahead of which nothing has moved yet, moved with
//!   the frame's velocity in a run in the symmetric frame) and before
//!   the flyer's rear release can have reached the target (its estimated arrival
//!   at the impact plane, L_f/U + L_f/c_L). Then nothing in the target has been
//!   released.
//! * In such a snapshot the **shocked region** is the contiguous run of columns
//!   from the front back towards the impact plane (x ≥ 0, the target's initial
//!   face) whose column-mean pressure stays at or above P_thr: the shock wave
//!   including its rise.
//! * P_thr = 10 % of the jump-condition estimate ρ₀₀ U v_i/2 of the scene (ρ₀₀ the
//!   sample's mean initial density from the first snapshot, U the scene's shock
//!   speed estimate).
//! * The snapshot's **bulk pressure** is the mean cell pressure over the region
//!   (the mean of its column means: the columns are equally tall); its **1σ** the
//!   standard deviation of the cell pressures there (the band around the column
//!   means in the paper's figure).
//! * The **front thickness** is the distance between the last columns at 10 % and
//!   at 90 % of that bulk pressure.
//! * Reported: means over the counted snapshots of the three, and the standard
//!   deviation of the bulk pressure over them.

use crate::output::read::RunFile;

/// The reduction of [`bulk_rows`]; NaN and 0 snapshots where none counted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowPressure {
    /// Mean over the snapshots of the region's mean cell pressure (Pa).
    pub mean: f64,
    /// Mean over the snapshots of the cell-pressure 1σ within the region (Pa).
    pub band: f64,
    /// Standard deviation over the snapshots of the region's mean (Pa).
    pub time_sd: f64,
    /// Mean front thickness, 10 % to 90 % of the region's mean (m).
    pub front_thickness: f64,
    /// Snapshots that counted.
    pub snapshots: usize,
}

impl RowPressure {
    /// Nothing counted.
    pub const NONE: RowPressure = RowPressure { mean: f64::NAN, band: f64::NAN, time_sd: f64::NAN, front_thickness: f64::NAN, snapshots: 0 };
}

/// What the reduction needs of the scene (SI).
#[derive(Clone, Copy, Debug)]
pub struct RowScene {
    /// The sample's initial extent along x (m).
    pub sample_x: [f64; 2],
    /// Velocity of the unshocked target in the grid (m/s; 0 in the target's frame).
    pub frame_velocity: f64,
    /// Threshold pressure P_thr (Pa).
    pub threshold: f64,
    /// Latest model time a snapshot may have (s).
    pub latest: f64,
}

/// One snapshot's region: (bulk pressure, its 1σ, front thickness), or None if the
/// front is not inside the sample.
/// `time` (s) places the unshocked sample in a moving frame.
pub fn snapshot_region(p: &[f64], x: &[f64], ny: usize, s: &RowScene, time: f64) -> Option<(f64, f64, f64)> {
    let nx = x.len();
    let means: Vec<f64> = (0..nx).map(|i| column_mean(p, nx, ny, i)).collect();
    let front = (0..nx).rev().find(|&i| means[i] >= s.threshold)?;
    let front_x = x[front] - s.frame_velocity * time;
    if !(front_x >= s.sample_x[0] && front_x <= s.sample_x[1]) {
        return None;
    }
    let mut back = front;
    while back > 0 && means[back - 1] >= s.threshold && x[back - 1] >= 0.0 {
        back -= 1;
    }
    let cells: Vec<f64> = (back..=front).flat_map(|i| (0..ny).map(move |j| p[j * nx + i])).collect();
    let n = cells.len() as f64;
    let mean = cells.iter().sum::<f64>() / n;
    let sd = (cells.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt();
    let last_at = |level: f64| (back..=front).rev().find(|&i| means[i] >= level).map_or(x[back], |i| x[i]);
    let thickness = last_at(0.1 * mean) - last_at(0.9 * mean);
    Some((mean, sd, thickness))
}

/// The snapshots that count for the bulk shock pressure (module docs): name, time,
/// pressure field and its region (bulk pressure, 1σ, front thickness).
pub fn counted(f: &RunFile, s: &RowScene) -> Result<Vec<(String, f64, Vec<f64>, (f64, f64, f64))>, String> {
    let (x, y) = f.grid()?;
    let mut found = Vec::new();
    for (snap, time) in f.snapshots()? {
        if time > s.latest || time <= 0.0 {
            continue;
        }
        let p = f.field(&snap, "pressure")?;
        if let Some(r) = snapshot_region(&p, &x, y.len(), s, time) {
            found.push((snap, time, p, r));
        }
    }
    Ok(found)
}

/// Per column of cells, the mean over y of the field `p` (ny × nx, row-major) and
/// the population 1σ of its cells.
pub fn column_means(p: &[f64], nx: usize, ny: usize) -> (Vec<f64>, Vec<f64>) {
    (0..nx)
        .map(|i| {
            let m = column_mean(p, nx, ny, i);
            let var = (0..ny).map(|j| (p[j * nx + i] - m).powi(2)).sum::<f64>() / ny as f64;
            (m, var.sqrt())
        })
        .unzip()
}

/// Mean over y of column `i` of the field `p` (ny × nx, row-major).
fn column_mean(p: &[f64], nx: usize, ny: usize, i: usize) -> f64 {
    (0..ny).map(|j| p[j * nx + i]).sum::<f64>() / ny as f64
}

/// The bulk shock pressure of the run file `f` from its field snapshots (module docs).
pub fn bulk_rows(f: &RunFile, s: &RowScene) -> Result<RowPressure, String> {
    let found: Vec<(f64, f64, f64)> = counted(f, s)?.into_iter().map(|c| c.3).collect();
    if found.is_empty() {
        return Ok(RowPressure::NONE);
    }
    let n = found.len() as f64;
    let mean = found.iter().map(|r| r.0).sum::<f64>() / n;
    let time_sd = (found.iter().map(|r| (r.0 - mean) * (r.0 - mean)).sum::<f64>() / n).sqrt();
    Ok(RowPressure {
        mean,
        band: found.iter().map(|r| r.1).sum::<f64>() / n,
        time_sd,
        front_thickness: found.iter().map(|r| r.2).sum::<f64>() / n,
        snapshots: found.len(),
    })
}

/// Mean of the cell field `name` of snapshot `snap` over the columns with x in `range`.
pub fn mean_over(f: &RunFile, snap: &str, name: &str, range: [f64; 2]) -> Result<f64, String> {
    let (x, y) = f.grid()?;
    let v = f.field(snap, name)?;
    let cols: Vec<usize> = (0..x.len()).filter(|&i| x[i] >= range[0] && x[i] < range[1]).collect();
    if cols.is_empty() {
        return Err(format!("no cell column lies in x ∈ [{}, {}) m", range[0], range[1]));
    }
    let (nx, v) = (x.len(), &v);
    let sum: f64 = cols.iter().flat_map(|&i| (0..y.len()).map(move |j| v[j * nx + i])).sum();
    Ok(sum / (cols.len() * y.len()) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A front at column 6 of a ramp 0 → 4 GPa over columns 3..6 behind a plateau:
    /// the region is the plateau plus the ramp, its mean and the thickness follow.
    #[test]
    fn region_of_a_ramped_front() {
        let x: Vec<f64> = (0..10).map(|i| i as f64 * 1e-3).collect();
        let col = [4.0e9, 4.0e9, 4.0e9, 3.0e9, 2.0e9, 1.0e9, 0.5e9, 0.0, 0.0, 0.0];
        let ny = 3;
        let p: Vec<f64> = (0..ny).flat_map(|_| col.iter().copied()).collect();
        let s = RowScene { sample_x: [4e-3, 8e-3], frame_velocity: 0.0, threshold: 0.4e9, latest: 1.0 };
        let (mean, sd, thick) = snapshot_region(&p, &x, ny, &s, 0.0).expect("front in the sample");
        let region = &col[0..7];
        let m = region.iter().sum::<f64>() / 7.0;
        assert!((mean - m).abs() < 1e-6 * m);
        let var = region.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / 7.0;
        assert!((sd - var.sqrt()).abs() < 1e-6 * m);
        // 10 % of the mean (0.264 GPa) last reached at x = 6 mm, 90 % (2.37 GPa) at 3 mm.
        assert!((thick - 3e-3).abs() < 1e-12, "thickness {thick}");
        // A front outside the sample counts for nothing.
        let s = RowScene { sample_x: [7e-3, 8e-3], ..s };
        assert!(snapshot_region(&p, &x, ny, &s, 0.0).is_none());
        // In a frame where the unshocked target moves at −1 km/s, after 1.5 µs the
        // sample that started at 7–8 mm has moved to 5.5–6.5 mm: the front at 6 mm is
        // inside it.
        let s = RowScene { frame_velocity: -1000.0, ..s };
        assert!(snapshot_region(&p, &x, ny, &s, 1.5e-6).is_some());
        assert!(snapshot_region(&p, &x, ny, &s, 0.0).is_none());
    }
}
