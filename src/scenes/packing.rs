//! Seeded random placement of non-overlapping chondrule disks in plates (docs/method.md §3.4).
//!
//! Each plate x ∈ [x0, x1], y ∈ [0, W) (periodic in y, period W) is filled on its
//! own: diameters are drawn uniformly in [d_min, d_max] until their total area
//! reaches the requested chondrule area (1 − A_mi)·(x1 − x0)·W, where
//! A_mi = matrix area / plate area. The draw that would overshoot is replaced by the
//! one diameter that fills the remainder exactly (it lies in [d_min, d_max]); a
//! remainder smaller than one d_min disk is left as matrix, so the achieved A_mi
//! exceeds the request by less than (π d_min²/4)/(plate area).
//!
//! The disks are then placed largest first (random sequential addition reaches higher
//! coverage when the small disks fill the gaps the large ones leave): each gets up to
//! [`RANDOM_TRIES`] uniformly random positions with the disk wholly inside the plate
//! along x; if all overlap, a lattice of candidate positions (spacing d_min/4, random
//! offset, scanned from a random start) is searched for a free one; a disk that still
//! finds no room is replaced by smaller ones of the same total area drawn in
//! [d_min, d) (the remainder below one d_min disk carried on to the next replacement,
//! so the bound on the achieved A_mi holds). After [`MAX_FAILURES`] such replacements per plate, or when a
//! d_min disk finds no room, the request cannot be packed and is refused.
//!
//! Overlap (centre distance < r_1 + r_2, with the y separation taken modulo W) is
//! tested against a uniform hash grid of buckets at least d_max wide, so each test
//! looks at the disks of 3 × 3 buckets only, whatever the number of disks.
//!
//! Plate k draws from `ChaCha8Rng::seed_from_u64(seed)` on stream k, so one plate's
//! layout does not change when another plate's size does. The placement is serial:
//! the same seed gives the same layout on any machine and thread count.

use crate::config::impact::Inclusion;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Random positions tried per disk before the lattice search.
pub const RANDOM_TRIES: usize = 2000;
/// Disks per plate that may be replaced by smaller ones before the request is refused.
pub const MAX_FAILURES: usize = 500;
/// Largest lattice searched for a free position (candidates).
pub const MAX_SCAN: usize = 1_000_000;

/// What to pack.
#[derive(Clone, Debug)]
pub struct PackRequest {
    /// Name and x range (m) of each plate.
    pub plates: Vec<(&'static str, [f64; 2])>,
    /// Period along y (m).
    pub width: f64,
    /// Diameter range (m).
    pub diameter: [f64; 2],
    /// Requested matrix abundance A_mi (fraction).
    pub matrix_abundance: f64,
    pub seed: u64,
}

/// The placed disks, the achieved matrix abundance of each plate, and how many drawn
/// disks of each plate found no room and were replaced by smaller ones (which skews
/// the size distribution towards d_min when it is not 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Packing {
    pub disks: Vec<Inclusion>,
    pub matrix_abundance: Vec<f64>,
    pub replaced: Vec<usize>,
}

/// Why a request cannot be packed: the abundance is too low to pack, or a plate is
/// too thin for the diameters.
#[derive(Clone, Debug, PartialEq)]
pub struct PackError {
    pub message: String,
    /// The plate that is too thin; None when the abundance cannot be packed.
    pub thin_plate: Option<&'static str>,
}

fn disk_area(d: f64) -> f64 {
    0.25 * PI * d * d
}

/// Diameters in [d_lo, d_hi] of total area `target` less a remainder below one d_lo
/// disk, the last one sized to fill exactly; returns the remainder (m²).
fn draw(rng: &mut ChaCha8Rng, target: f64, d_lo: f64, d_hi: f64, out: &mut Vec<f64>) -> f64 {
    let a_min = disk_area(d_lo);
    let mut filled = 0.0;
    while target - filled >= a_min {
        let deficit = target - filled;
        let d = if d_hi > d_lo { rng.random_range(d_lo..d_hi) } else { d_lo };
        if disk_area(d) > deficit {
            out.push((4.0 * deficit / PI).sqrt().clamp(d_lo, d_hi));
            return 0.0;
        }
        out.push(d);
        filled += disk_area(d);
    }
    target - filled
}

/// Disks placed so far in one plate, bucketed.
struct Hash {
    x0: f64,
    width: f64,
    nbx: usize,
    nby: usize,
    bw: f64,
    bh: f64,
    buckets: Vec<Vec<u32>>,
    disks: Vec<([f64; 2], f64)>,
}

impl Hash {
    fn new(x: [f64; 2], width: f64, d_max: f64) -> Self {
        let nbx = (((x[1] - x[0]) / d_max).floor() as usize).max(1);
        let nby = ((width / d_max).floor() as usize).max(1);
        Self { x0: x[0], width, nbx, nby, bw: (x[1] - x[0]) / nbx as f64, bh: width / nby as f64, buckets: vec![Vec::new(); nbx * nby], disks: Vec::new() }
    }

    fn bucket(&self, c: [f64; 2]) -> (usize, usize) {
        let ix = (((c[0] - self.x0) / self.bw).floor().max(0.0) as usize).min(self.nbx - 1);
        let iy = ((c[1] / self.bh).floor().max(0.0) as usize).min(self.nby - 1);
        (ix, iy)
    }

    fn free(&self, c: [f64; 2], r: f64) -> bool {
        let (ix, iy) = self.bucket(c);
        let all = [(iy + self.nby - 1) % self.nby, iy, (iy + 1) % self.nby];
        // Fewer than three rows: every row once, so no disk is tested twice.
        let rows: &[usize] = if self.nby >= 3 { &all } else { &[0, 1][..self.nby] };
        for bx in ix.saturating_sub(1)..=(ix + 1).min(self.nbx - 1) {
            for &by in rows {
                for &k in &self.buckets[by * self.nbx + bx] {
                    let (o, ro) = self.disks[k as usize];
                    let dx = c[0] - o[0];
                    let mut dy = c[1] - o[1];
                    dy -= self.width * (dy / self.width).round();
                    if dx * dx + dy * dy < (r + ro) * (r + ro) {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn insert(&mut self, c: [f64; 2], r: f64) {
        let (ix, iy) = self.bucket(c);
        self.buckets[iy * self.nbx + ix].push(self.disks.len() as u32);
        self.disks.push((c, r));
    }
}

/// A free centre for a disk of radius `r` in plate `x`, or None.
fn find_spot(rng: &mut ChaCha8Rng, hash: &Hash, x: [f64; 2], width: f64, r: f64, spacing: f64) -> Option<[f64; 2]> {
    let (lo, hi) = (x[0] + r, x[1] - r);
    for _ in 0..RANDOM_TRIES {
        let c = [if hi > lo { rng.random_range(lo..hi) } else { lo }, rng.random_range(0.0..width)];
        if hash.free(c, r) {
            return Some(c);
        }
    }
    let nx = (((hi - lo) / spacing).floor() as usize) + 1;
    let ny = ((width / spacing).floor() as usize).max(1);
    if nx.saturating_mul(ny) > MAX_SCAN {
        return None;
    }
    let (ox, oy) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
    let n = nx * ny;
    let start = rng.random_range(0..n);
    for m in 0..n {
        let k = (start + m) % n;
        let (i, j) = (k % nx, k / nx);
        let cx = (lo + (i as f64 + ox) * spacing).min(hi);
        let cy = (j as f64 + oy) * (width / ny as f64);
        if hash.free([cx, cy], r) {
            return Some([cx, cy]);
        }
    }
    None
}

/// Packs every plate of `req` (see the module docs).
pub fn pack(req: &PackRequest) -> Result<Packing, PackError> {
    let [d_min, d_max] = req.diameter;
    let w = req.width;
    let a = req.matrix_abundance;
    let mut disks = Vec::new();
    let mut abundance = Vec::new();
    let mut replaced = Vec::new();
    for (p, &(name, x)) in req.plates.iter().enumerate() {
        let thickness = x[1] - x[0];
        if a < 1.0 && thickness < d_max {
            return Err(PackError {
                message: format!("the {name} plate is {thickness:.4e} m thick, thinner than the largest chondrule diameter {d_max:.4e} m"),
                thin_plate: Some(name),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(req.seed);
        rng.set_stream(p as u64);
        let area = thickness * w;
        let mut list = Vec::new();
        // Area still to place after the draws: a replaced disk's remainder is carried
        // into the next replacement, so that replacements do not add up to a bias.
        let mut carry = draw(&mut rng, (1.0 - a) * area, d_min, d_max, &mut list);
        list.sort_by(|a, b| b.total_cmp(a));
        let mut queue: std::collections::VecDeque<f64> = list.into();
        let mut hash = Hash::new(x, w, d_max);
        let mut failures = 0;
        let mut solid = 0.0;
        while let Some(d) = queue.pop_front() {
            let r = 0.5 * d;
            if let Some(c) = find_spot(&mut rng, &hash, x, w, r, 0.25 * d_min) {
                hash.insert(c, r);
                solid += disk_area(d);
                disks.push(Inclusion { centre: c, radius: r, plate: p });
                continue;
            }
            failures += 1;
            if failures > MAX_FAILURES || d <= d_min * (1.0 + 1e-9) {
                return Err(PackError {
                    message: format!(
                        "value {a}: cannot pack chondrules of {d_min:.3e}–{d_max:.3e} m to a matrix abundance of {a} in the {name} plate \
                         (random placement stalled at {:.3} after {failures} disk(s) found no room); ask for a larger abundance",
                        1.0 - solid / area
                    ),
                    thin_plate: None,
                });
            }
            let mut smaller = Vec::new();
            carry = draw(&mut rng, disk_area(d) + carry, d_min, d, &mut smaller);
            queue.extend(smaller);
            queue.make_contiguous().sort_by(|a, b| b.total_cmp(a));
        }
        abundance.push(1.0 - solid / area);
        replaced.push(failures);
    }
    Ok(Packing { disks, matrix_abundance: abundance, replaced })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn req(a: f64, seed: u64) -> PackRequest {
        PackRequest { plates: vec![("sample", [0.0, 4e-3]), ("buffer", [4e-3, 6e-3])], width: 5e-3, diameter: [0.3e-3, 1e-3], matrix_abundance: a, seed }
    }

    #[test]
    fn disks_stay_inside_their_plate_and_do_not_overlap() {
        let p = pack(&req(0.4, 3)).unwrap();
        let w = 5e-3;
        for (i, a) in p.disks.iter().enumerate() {
            let x = [[0.0, 4e-3], [4e-3, 6e-3]][a.plate];
            assert!(a.centre[0] - a.radius >= x[0] - 1e-15 && a.centre[0] + a.radius <= x[1] + 1e-15, "{a:?}");
            assert!((0.0..w).contains(&a.centre[1]));
            for b in &p.disks[i + 1..] {
                let dx = a.centre[0] - b.centre[0];
                let mut dy = a.centre[1] - b.centre[1];
                dy -= w * (dy / w).round();
                assert!(dx.hypot(dy) >= (a.radius + b.radius) * (1.0 - 1e-12), "{a:?} overlaps {b:?}");
            }
        }
    }

    #[test]
    fn plate_streams_are_independent() {
        let a = pack(&req(0.6, 9)).unwrap();
        let mut r = req(0.6, 9);
        r.plates[1].1 = [4e-3, 8e-3];
        let b = pack(&r).unwrap();
        let sample = |p: &Packing| p.disks.iter().filter(|d| d.plate == 0).copied().collect::<Vec<_>>();
        assert_eq!(sample(&a), sample(&b));
        assert_ne!(a.disks.len(), b.disks.len());
    }

    #[test]
    fn ten_thousand_disks_are_fast() {
        let r = PackRequest { plates: vec![("sample", [0.0, 0.12])], width: 0.05, diameter: [0.3e-3, 1e-3], matrix_abundance: 0.3, seed: 1 };
        let t = std::time::Instant::now();
        let p = pack(&r).unwrap();
        assert!(p.disks.len() > 10_000, "{}", p.disks.len());
        assert!((p.matrix_abundance[0] - 0.3).abs() < 0.01, "{}", p.matrix_abundance[0]);
        assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
    }
}
