//! Cycle throughput (cell-updates per second) on 1 and 2 threads for the three
//! benchmark scenes under `configs/bench/`:
//!
//! * `cloverleaf`: CloverLeaf's bm_short deck, 960 × 960 ideal gas, the single-material
//!   path (fresh deck every 87 cycles, as CloverLeaf runs it);
//! * `planar_porous`: dense dunite onto 50 %-porous dunite, tabular EOS, strength,
//!   ε–α compaction and one material-flux tracer per cell, 420 × 64 cells;
//! * `reference_10cppr`: the reference chondrule scene at 10 cppr (111 188 cells).
//!
//! The multi-material scenes are first run for a few cycles so the shock is in the
//! grid, then timed from that state (restarted from it every `cycles` cycles, so
//! every sample times the same stretch of the run). Only `Solver::cycle` is timed,
//! with the pool's workers kept polling as `mesoshock run` keeps them.
//! The state's bytes per cell are printed before each group.
//!
//! Run: `cargo bench --bench cycle [-- NAME]`. Criterion's "thrpt" line is
//! cell-updates/s ("elem/s").

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mesoshock::config::Scene;
use mesoshock::hydro::Solver;
use mesoshock::hydro::kernel::with_active_workers;
use mesoshock::scenes::load_scene;
use mesoshock::setup;
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn scene(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/bench").join(name);
    load_scene(&path, &[]).expect("bench scene").0
}

/// A solver advanced `warm` cycles from the scene's initial state.
fn warmed(scene: &Scene, warm: u64) -> Solver {
    let mut s = setup::solver(scene);
    for _ in 0..warm {
        s.cycle(f64::INFINITY, false).expect("stable warm-up");
    }
    s
}

/// Benchmarks `cycles`-cycle stretches from the warmed state on 1 and 2 threads.
fn bench_scene(c: &mut Criterion, file: &str, group_name: &str, warm: u64, cycles: u64, measure: Duration) {
    let scene = scene(file);
    let cells = (scene.grid.cells[0] * scene.grid.cells[1]) as u64;
    let mut group = c.benchmark_group(group_name);
    group.sample_size(10).measurement_time(measure).warm_up_time(Duration::from_secs(1));
    group.throughput(Throughput::Elements(cells));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
        let start_state = pool.install(|| warmed(&scene, warm));
        eprintln!("{group_name}: {cells} cells, state + scratch {:.0} bytes per cell", bytes_per_cell(&start_state, cells));
        let mut solver = pool.install(|| warmed(&scene, warm));
        let mut done = 0;
        group.bench_function(format!("{threads}_threads"), |b| {
            b.iter_custom(|iters| {
                pool.install(|| {
                    with_active_workers(|workers| {
                        let mut spent = Duration::ZERO;
                        for _ in 0..iters {
                            if done == cycles {
                                // Not timed: back to the start of the stretch.
                                solver = warmed(&scene, warm);
                                done = 0;
                            }
                            workers.keep_polling();
                            let t0 = Instant::now();
                            solver.cycle(f64::INFINITY, false).expect("stable");
                            spent += t0.elapsed();
                            done += 1;
                        }
                        spent
                    })
                })
            })
        });
    }
    group.finish();
}

/// Bytes of state and scratch per interior cell (ghost layers included in the bytes).
fn bytes_per_cell(s: &Solver, cells: u64) -> f64 {
    s.memory_bytes() as f64 / cells as f64
}

fn cloverleaf(c: &mut Criterion) {
    bench_scene(c, "cloverleaf.toml", "cloverleaf_960x960", 0, 87, Duration::from_secs(20));
}

fn planar_porous(c: &mut Criterion) {
    bench_scene(c, "planar_porous.toml", "planar_porous_420x64", 50, 200, Duration::from_secs(20));
}

fn reference_10cppr(c: &mut Criterion) {
    bench_scene(c, "reference_10cppr.toml", "reference_10cppr", 20, 100, Duration::from_secs(30));
}

criterion_group!(benches, cloverleaf, planar_porous, reference_10cppr);
criterion_main!(benches);
