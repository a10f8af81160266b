//! Tabular EOS throughput: lookups (ρ, e) → (P, c) per second on the shipped dunite
//! table, and the share of cycle time spent in the EOS on a two-material impact.
//!
//! Run: `cargo bench --bench eos`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mesoshock::eos::library::load;
use mesoshock::scenes::parse_scene;
use mesoshock::setup;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;
use std::path::Path;

fn lookups(c: &mut Criterion) {
    let t = load("dunite", Path::new(".")).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let states: Vec<(f64, f64)> = (0..100_000).map(|_| (rng.random_range(2500.0..6000.0), rng.random_range(1e4..5e6))).collect();
    let mut g = c.benchmark_group("table_eos");
    g.throughput(Throughput::Elements(states.len() as u64));
    g.bench_function("state_random_100k", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(rho, e) in &states {
                acc += t.pressure_sound(black_box(rho), black_box(e)).0;
            }
            acc
        })
    });
    g.finish();
}

fn eos_share(_c: &mut Criterion) {
    let text = r#"
[grid]
cells = [400, 40]
size = [0.004, 4e-4]
[time]
end = 1.0
max_cycles = 200
[boundary]
x_low = "outflow"
x_high = "outflow"
[[materials]]
name = "flyer"
eos = { type = "table", table = "dunite" }
[[materials]]
name = "target"
eos = { type = "table", table = "serpentine" }
[initial.background]
material = "target"
density = 2500.0
pressure = 1.0e5
[[initial.regions]]
half_plane = { normal = [1.0, 0.0], offset = 0.0015 }
state = { material = "flyer", density = 3320.0, pressure = 1.0e5, velocity = [2000.0, 0.0] }
"#;
    let scene = parse_scene(text, "bench.toml", &[]).unwrap();
    let mut s = setup::solver(&scene);
    for _ in 0..200 {
        s.cycle(f64::INFINITY, false).unwrap();
    }
    eprintln!(
        "two-material table impact, 400×40, 200 cycles: {:.1} % of cycle time in the EOS ({:.3} s of {:.3} s)",
        100.0 * s.eos_seconds / s.cycle_seconds,
        s.eos_seconds,
        s.cycle_seconds
    );
}

criterion_group!(benches, lookups, eos_share);
criterion_main!(benches);
