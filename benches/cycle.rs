//! Cycle throughput (cell-updates per second) of the hydro core on the CloverLeaf
//! benchmark deck (960 × 960 ideal gas), on 1 and 2 threads.
//!
//! Run: `cargo bench --bench cycle`. Criterion's "thrpt" line is cell-updates/s.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mesoshock::config::load_scene;
use mesoshock::setup;
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn cloverleaf(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/bench/cloverleaf.toml");
    let (scene, _) = load_scene(&path, &[]).expect("bench scene");
    let mut group = c.benchmark_group("cloverleaf_960x960");
    group.sample_size(10).measurement_time(Duration::from_secs(20)).warm_up_time(Duration::from_secs(2));
    let cells = (scene.grid.cells[0] * scene.grid.cells[1]) as u64;
    group.throughput(Throughput::Elements(cells));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut solver = setup::solver(&scene);
        eprintln!("state + scratch: {:.0} bytes per cell", solver.state.bytes_per_cell());
        group.bench_function(format!("{threads}_threads"), |b| {
            b.iter_custom(|iters| {
                pool.install(|| {
                    let mut spent = Duration::ZERO;
                    for _ in 0..iters {
                        // A fresh deck every 87 cycles, as CloverLeaf's bm_short runs;
                        // the set-up is not timed.
                        if solver.state.cycle >= 87 {
                            solver = setup::solver(&scene);
                        }
                        let start = Instant::now();
                        solver.cycle(f64::INFINITY, false).expect("stable");
                        spent += start.elapsed();
                    }
                    spent
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, cloverleaf);
criterion_main!(benches);
