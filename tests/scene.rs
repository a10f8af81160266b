//! Planar-impact mesoscale scenes: the chondrule layout (seeded, non-overlapping,
//! at the requested abundance), the `--set` keys a study sweeps, and the `check`,
//! `setup --png` and PNG snapshot paths of the binary.

use mesoshock::config::{EosSpec, Mesoscale, Scene, TracerMethod};
use mesoshock::scenes::load_scene;
use std::path::{Path, PathBuf};
use std::process::Command;

fn reference() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/reference.toml")
}

fn scene(sets: &[&str]) -> Scene {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_scene(&reference(), &sets).unwrap_or_else(|e| panic!("{e}")).0
}

fn meso(s: &Scene) -> &Mesoscale {
    s.mesoscale.as_ref().expect("a mesoscale scene")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mesoshock"))
}

fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn same_seed_same_layout_other_seed_other_layout() {
    let a = scene(&["seed=5"]);
    let b = scene(&["seed=5"]);
    let c = scene(&["seed=6"]);
    assert!(!meso(&a).disks.is_empty());
    assert_eq!(meso(&a).disks, meso(&b).disks);
    assert_eq!(a.initial.regions, b.initial.regions);
    assert_ne!(meso(&a).disks, meso(&c).disks);
    // The layout does not depend on the resolution (a resolution study keeps it).
    assert_eq!(meso(&a).disks, meso(&scene(&["seed=5", "resolution.cppr=3"])).disks);
}

#[test]
fn achieved_abundance_is_within_one_percent() {
    for a in [0.3, 0.5, 0.7, 0.8] {
        let s = scene(&[&format!("sample.matrix_abundance={a}")]);
        let m = meso(&s);
        assert_eq!(m.matrix_abundance_requested, a);
        let got = m.plate("sample").unwrap().matrix_abundance;
        assert!((got - a).abs() <= 0.01, "A_mi = {a}: achieved {got}");
        assert_eq!(got, m.matrix_abundance);
        // the achieved value is the disks' area, not a bookkeeping number
        let p = m.plate("sample").unwrap();
        let solid: f64 = m.disks.iter().filter(|d| m.plates[d.plate].name == "sample").map(|d| std::f64::consts::PI * d.radius * d.radius).sum();
        let area = p.thickness() * m.width;
        assert!((1.0 - solid / area - got).abs() < 1e-12);
        assert!((m.bulk_porosity - got * 0.7).abs() < 1e-12);
    }
}

#[test]
fn no_two_disks_overlap_even_across_the_periodic_sides() {
    let s = scene(&["sample.matrix_abundance=0.3", "seed=11"]);
    let m = meso(&s);
    let w = m.width;
    let mut wrapped = 0;
    for (i, a) in m.disks.iter().enumerate() {
        let p = &m.plates[a.plate];
        assert!(a.centre[0] - a.radius >= p.x[0] - 1e-15 && a.centre[0] + a.radius <= p.x[1] + 1e-15, "{a:?} leaves the {} plate", p.name);
        assert!((0.0..w).contains(&a.centre[1]), "{a:?}");
        if a.centre[1] < a.radius || a.centre[1] > w - a.radius {
            wrapped += 1;
        }
        for b in &m.disks[i + 1..] {
            let dx = a.centre[0] - b.centre[0];
            let mut dy = a.centre[1] - b.centre[1];
            dy -= w * (dy / w).round();
            assert!(dx.hypot(dy) >= (a.radius + b.radius) * (1.0 - 1e-12), "{a:?} overlaps {b:?}");
        }
    }
    // disks crossing y = 0 or y = W exist and are painted on both sides
    assert!(wrapped > 0);
    let disk_regions = s.initial.regions.iter().filter(|r| r.disk.is_some()).count();
    assert_eq!(disk_regions, m.disks.len() + wrapped);
}

#[test]
fn impossible_abundance_is_refused_naming_the_key() {
    let t = std::time::Instant::now();
    let e = load_scene(&reference(), &["sample.matrix_abundance=0.05".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("sample.matrix_abundance"));
    assert!(e.message.contains("0.05") && e.message.contains("cannot pack"), "{e}");
    assert!(t.elapsed().as_secs_f64() < 10.0);
    let e = load_scene(&reference(), &["sample.matrix_abundance=1.5".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("sample.matrix_abundance"));
    // the value came from --set, so the error names the override, not the file
    assert!(e.to_string().starts_with("--set: sample.matrix_abundance: ") && e.message.contains("1.5"), "{e}");
}

#[test]
fn required_set_keys_change_what_they_should() {
    let base = scene(&[]);
    let m0 = meso(&base);

    let s = scene(&["impact.velocity=1000"]);
    assert_eq!(meso(&s).velocity, 1000.0);
    let flyer = &s.initial.regions[0];
    assert_eq!(flyer.state.velocity, [1000.0, 0.0]);
    assert_eq!(s.initial.regions[1].state.velocity, [0.0, 0.0]);
    assert!(meso(&s).end_time > m0.end_time, "a slower impact takes longer");
    let flyer_disks = s.initial.regions.iter().filter(|r| r.disk.is_some() && r.state.velocity[0] == 1000.0).count();
    assert!(flyer_disks > 0);

    let s = scene(&["sample.matrix_abundance=0.5"]);
    assert!((meso(&s).matrix_abundance - 0.5).abs() <= 0.01);
    assert!(meso(&s).disks.len() > m0.disks.len());

    let s = scene(&["matrix.porosity=0.6"]);
    assert_eq!(s.materials[0].name, "matrix");
    assert_eq!(s.materials[0].porosity.as_ref().unwrap().porosity, 0.6);
    assert!((meso(&s).bulk_porosity - 0.6 * meso(&s).matrix_abundance).abs() < 1e-12);

    let s = scene(&["matrix.material=serpentine"]);
    assert_eq!(s.materials[0].eos, EosSpec::Table { table: "serpentine".into() });
    assert_eq!(s.materials[0].strength.as_ref().unwrap().melt_temperature, Some(1098.0));
    assert_eq!(s.materials[1].eos, EosSpec::Table { table: "dunite".into() });
    assert_eq!(base.materials[0].strength.as_ref().unwrap().melt_temperature, Some(1373.0));
    let e = load_scene(&reference(), &["matrix.material=granite".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("matrix.material"));

    let s = scene(&["resolution.cppr=20"]);
    assert_eq!(meso(&s).cppr, 20.0);
    assert!((meso(&s).cell_size - m0.cell_size / 2.0).abs() < 1e-15);
    assert_eq!(s.grid.cells[1], 2 * base.grid.cells[1]);
    assert_eq!(meso(&s).disks, m0.disks);

    let s = scene(&["resolution.cell_size=5e-5"]);
    assert_eq!(meso(&s).cell_size, 5e-5);
    assert!((meso(&s).cppr - 0.325e-3 / 5e-5).abs() < 1e-9);
    let e = load_scene(&reference(), &["resolution.cell_size=5e-5".into(), "resolution.cppr=4".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("resolution"));

    let s = scene(&["seed=2"]);
    assert_eq!(meso(&s).seed, 2);
    let e = load_scene(&reference(), &["seed=-1".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("seed"));

    let s = scene(&["time.end=1e-6"]);
    assert_eq!(s.time.end, 1e-6);
    assert!(!meso(&s).end_time_auto);
    let s = scene(&["time.end=auto"]);
    assert!(meso(&s).end_time_auto);
    assert_eq!(s.time.end, m0.end_time);
    let e = load_scene(&reference(), &["time.end=soon".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("time.end"));
    assert!(e.message.contains("auto"), "{e}");

    assert_eq!(m0.tracers.method, TracerMethod::Material);
    assert_eq!(meso(&scene(&["tracers.method=velocity"])).tracers.method, TracerMethod::Velocity);
    let e = load_scene(&reference(), &["tracers.method=fluid".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("tracers.method"));
    assert!(e.message.contains("`fluid`") && e.message.contains("`material` or `velocity`"), "{e}");

    let s = scene(&["chondrules.diameter=[0.2e-3,0.4e-3]"]);
    assert!(meso(&s).disks.iter().all(|d| (0.1e-3..=0.2e-3).contains(&d.radius)));
    let s = scene(&["cover.thickness=2e-3"]);
    let c = meso(&s).plate("cover").unwrap();
    assert_eq!((c.thickness(), c.derived), (2e-3, false));
    let e = load_scene(&reference(), &["cover.thickness=0.5e-3".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("cover.thickness"));
    assert!(e.message.contains("thinner than the largest chondrule diameter"), "{e}");
    let e = load_scene(&reference(), &["matrix.porosity=1.2".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("matrix.porosity"));
    let e = load_scene(&reference(), &["impact.velocty=1".into()]).unwrap_err();
    assert!(e.to_string().contains("did you mean `velocity`?"), "{e}");
}

#[test]
fn derived_plates_follow_their_criteria() {
    let s = scene(&[]);
    let m = meso(&s);
    let t = |n: &str| m.plate(n).unwrap().thickness();
    let (l_f, l_c, l_s, l_b) = (t("flyer"), t("cover"), t("sample"), t("buffer"));
    assert!(m.plates.iter().all(|p| p.derived));
    assert!((l_c - 4e-3).abs() < 1e-15 && (l_s - 4e-3).abs() < 1e-15);
    // flyer: its rear release reaches the sample's far side after the shock
    let (u, c) = (m.shock_speed, m.release_speed);
    assert!(c > u && u > 0.0);
    assert!(l_f / u + (l_f + l_c + l_s) / c >= (l_c + l_s) / u);
    // auto end: the release head has passed the sample
    assert!(m.end_time >= l_f / u + (l_f + l_c + l_s) / c);
    // buffer: a release from its far end, with 25 % faster waves, arrives after the end
    let k = 1.25;
    assert!((l_c + l_s + l_b) / (k * u) + l_b / (k * c) >= m.end_time * (1.0 - 1e-12));
    // plates tile the target, the grid ends at the buffer's far side, void left of the flyer
    assert_eq!(m.plates[0].x[1], 0.0);
    for w in m.plates.windows(2) {
        assert_eq!(w[0].x[1], w[1].x[0]);
    }
    let x_end = s.grid.origin[0] + s.grid.size[0];
    assert!((x_end - m.plates[3].x[1]).abs() < 1e-12);
    assert!(m.plates[0].x[0] - s.grid.origin[0] >= 8.0 * m.cell_size * (1.0 - 1e-9));
    assert!(s.grid.cells[0] * s.grid.cells[1] < 200_000, "{:?}", s.grid.cells);
}

#[test]
fn initial_state_is_at_300_kelvin() {
    // The set-up time is reported by `mesoshock run` and measured in benches, not
    // asserted here: a shared machine's load makes wall-clock limits flaky.
    use mesoshock::eos::EquationOfState;
    let s = scene(&[]);
    let g = mesoshock::setup::grid(&s);
    let eos: Vec<_> = s.materials.iter().map(|m| mesoshock::setup::eos(&m.eos, &s.base_dir)).collect();
    let (_, mats) = mesoshock::setup::initial_state(&s, &g, &eos);
    let m = mats.unwrap();
    // a pure matrix cell and a pure chondrule cell sit at 300 K on their tables
    let pure = |n: usize| (0..g.len()).find(|&k| m.volume_fraction(n)[k] == 1.0).unwrap();
    let (km, kc) = (pure(0), pure(1));
    let alpha0 = 1.0 / (1.0 - 0.7);
    assert!((m.equations_of_state()[0].temperature(alpha0 * m.density(0)[km], m.specific_energy(0)[km]) - 300.0).abs() < 0.5);
    assert!((m.equations_of_state()[1].temperature(m.density(1)[kc], m.specific_energy(1)[kc]) - 300.0).abs() < 0.5);
    assert!((m.density(1)[kc] - 3320.0).abs() < 1.0, "{}", m.density(1)[kc]);
    assert!((m.density(0)[km] * alpha0 - m.density(1)[kc]).abs() < 1e-9, "the matrix solid at the chondrule density");
    // near the tables' reference pressure of 1e5 Pa, not the 5 MPa of ρ_ref at 300 K
    let (pc, _) = m.equations_of_state()[1].pressure_sound(m.density(1)[kc], m.specific_energy(1)[kc]);
    let (ps, _) = m.equations_of_state()[0].pressure_sound(alpha0 * m.density(0)[km], m.specific_energy(0)[km]);
    assert!((pc - 1e5).abs() < 1e4 && (ps - 1e5).abs() < 1e4, "P_chondrule {pc} Pa, P_matrix solid {ps} Pa");
    // the chondrule volume in the sample's cells matches the disks' area
    let meso = meso(&s);
    let p = meso.plate("sample").unwrap();
    let (mut chondrule, mut total) = (0.0, 0.0);
    for j in 0..g.ny as isize {
        for i in 0..g.nx as isize {
            let x = g.xc(i);
            if x > p.x[0] && x < p.x[1] {
                chondrule += m.volume_fraction(1)[g.c(i, j)];
                total += 1.0;
            }
        }
    }
    assert!((1.0 - chondrule / total - meso.matrix_abundance).abs() < 0.01, "{}", 1.0 - chondrule / total);
}

#[test]
fn check_prints_the_derived_values() {
    let out = bin().arg("check").arg(reference()).output().unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    for key in [
        "plate      flyer",
        "plate      sample",
        "(derived)",
        "chondrules ",
        "requested 0.7000, achieved 0.70",
        "φ_bi",
        "10.000 cells per mean radius",
        "end time",
        "auto",
    ] {
        assert!(s.contains(key), "`{key}` missing in:\n{s}");
    }
}

#[test]
fn setup_draws_the_initial_materials() {
    let dir = tempfile::tempdir().unwrap();
    let png_path = dir.path().join("layout.png");
    let out = bin().arg("setup").arg(reference()).arg("--png").arg(&png_path).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let s = scene(&[]);
    let g = mesoshock::setup::grid(&s);
    let lay = mesoshock::plot::map::field_layout(&mesoshock::plot::map::MapGeometry::of(&g));
    let m = lay.map;
    let k = mesoshock::output::png::scale_for(g.nx, g.ny);
    let (w, h, rgb) = decode(&png_path);
    let (w, h) = (w as usize, h as usize);
    // The map, one block of pixels per cell, inside a frame with axes and a legend.
    assert_eq!((m.w, m.h, h), (g.nx * k, g.ny * k, lay.height));
    assert!(w > m.x + m.w + 40, "a legend right of the map: {w}");
    let px = |x: usize, y: usize| -> [u8; 3] { rgb[3 * (y * w + x)..3 * (y * w + x) + 3].try_into().unwrap() };
    let on_map = |c: [u8; 3]| (m.y..m.y + m.h).flat_map(|y| (m.x..m.x + m.w).map(move |x| (x, y))).filter(|&(x, y)| px(x, y) == c).count();
    use mesoshock::output::png::{LINE_COLOUR, VOID_COLOUR, material_colour};
    assert!(on_map(material_colour("chondrule", 1)) > 0);
    assert!(on_map(material_colour("matrix", 0)) > on_map(material_colour("chondrule", 1)));
    assert!(on_map(VOID_COLOUR) > 0);
    assert_eq!(on_map(LINE_COLOUR), 4 * m.h, "four plate-boundary lines across the map");
    let dark = |xs: std::ops::Range<usize>, ys: std::ops::Range<usize>| {
        xs.flat_map(|x| ys.clone().map(move |y| (x, y))).filter(|&(x, y)| px(x, y).iter().all(|&c| c < 100)).count()
    };
    assert!(dark(0..m.x - 8, m.y..m.y + m.h) > 20, "y axis numbers and label");
    assert!(dark(m.x..m.x + m.w, m.y + m.h + 8..h) > 40, "x axis numbers and label");
    // the legend: a swatch of each material and of void, with its name, right of the map
    let legend = |c: [u8; 3]| (m.y..h).flat_map(|y| (m.x + m.w..w).map(move |x| (x, y))).filter(|&(x, y)| px(x, y) == c).count();
    for c in [material_colour("matrix", 0), material_colour("chondrule", 1), VOID_COLOUR] {
        assert!(legend(c) > 20, "legend swatch {c:?}");
    }
    // an existing file is kept without --force
    let again = bin().arg("setup").arg(reference()).arg("--png").arg(&png_path).output().unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
}

#[test]
fn a_tiny_run_writes_field_pictures_with_a_colour_bar() {
    let dir = tempfile::tempdir().unwrap();
    let h5 = dir.path().join("tiny.h5");
    let out = bin()
        .arg("run")
        .arg(reference())
        .args(["--set", "resolution.cppr=1", "--set", "time.max_cycles=2", "--set", "output.png=[\"pressure\",\"porosity\"]", "--quiet", "-o"])
        .arg(&h5)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let s = scene(&["resolution.cppr=1"]);
    let g = mesoshock::setup::grid(&s);
    let lay = mesoshock::plot::map::field_layout(&mesoshock::plot::map::MapGeometry::of(&g));
    let (m, bar) = (lay.map, lay.bar);
    // one block of pixels per cell, square cells square: the domain's aspect ratio
    let k = mesoshock::output::png::scale_for(g.nx, g.ny);
    assert_eq!((m.w, m.h), (g.nx * k, g.ny * k));
    for field in ["pressure", "porosity"] {
        for index in [0, 1] {
            let p = dir.path().join(format!("tiny_{field}_{index:06}.png"));
            let (w, h, rgb) = decode(&p);
            let (w, h) = (w as usize, h as usize);
            assert_eq!(h, lay.height, "{field}");
            assert!(w > bar.x + bar.w + 20, "colour bar numbers and label right of the bar: {w}");
            let px = |x: usize, y: usize| -> [u8; 3] { rgb[3 * (y * w + x)..3 * (y * w + x) + 3].try_into().unwrap() };
            // the colour bar's top and bottom are the map's ends
            assert_eq!(px(bar.x + bar.w / 2, bar.y), mesoshock::output::png::viridis(1.0));
            assert_eq!(px(bar.x + bar.w / 2, bar.y + bar.h - 1), mesoshock::output::png::viridis(0.0));
            // the map: viridis colours (or the grey of non-finite values) only
            let on_map = (m.y..m.y + m.h).step_by(3).flat_map(|y| (m.x..m.x + m.w).step_by(7).map(move |x| (x, y)));
            let viridis: Vec<[u8; 3]> = (0..=1000).map(|t| mesoshock::output::png::viridis(t as f64 / 1000.0)).collect();
            for (x, y) in on_map {
                let c = px(x, y);
                assert!(
                    c == mesoshock::plot::map::NAN_COLOUR || viridis.iter().any(|v| v.iter().zip(&c).all(|(a, b)| a.abs_diff(*b) <= 1)),
                    "{field} at ({x}, {y}): {c:?}"
                );
            }
            // ink: axis numbers left of and below the map, title above, bar numbers right
            let dark = |xs: std::ops::Range<usize>, ys: std::ops::Range<usize>| {
                xs.flat_map(|x| ys.clone().map(move |y| (x, y))).filter(|&(x, y)| px(x, y).iter().all(|&c| c < 100)).count()
            };
            assert!(dark(0..m.x - 8, m.y..m.y + m.h) > 20, "y axis numbers and label");
            assert!(dark(m.x..m.x + m.w, m.y + m.h + 8..h) > 40, "x axis numbers and label");
            assert!(dark(0..w, 0..m.y - 8) > 40, "title");
            assert!(dark(bar.x + bar.w + 8..w, 0..h) > 40, "colour bar numbers and label");
        }
    }
    let e = bin().arg("check").arg(reference()).args(["--set", "output.png=[\"presure\"]"]).output().unwrap();
    assert_eq!(e.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&e.stderr).contains("output.png.0"));
}

/// `sample.shock_duration` sizes the flyer so that the estimated shock duration at
/// the sample's far side (release arrival minus shock arrival, from the scene's own
/// speed estimates) is the one asked for; it cannot be combined with a given flyer.
#[test]
fn shock_duration_sizes_the_flyer() {
    for d in [5e-6, 20e-6] {
        let s = scene(&[&format!("sample.shock_duration={d}"), "resolution.cppr=2.5"]);
        let m = meso(&s);
        let (u, c) = (m.shock_speed, m.release_speed);
        let l_f = m.plate("flyer").unwrap().thickness();
        let x_s = m.plate("sample").unwrap().x[1];
        let duration = l_f / u + (l_f + x_s) / c - x_s / u;
        assert!((duration - d).abs() < 1e-12 * d.max(1.0), "asked {d} s, got {duration} s");
        let t = m.timeline();
        assert!((t.duration_out - d).abs() < 1e-12 && (t.shock_out - x_s / u).abs() < 1e-15);
        assert!(!m.plate("flyer").unwrap().derived || l_f > 0.0);
    }
    let sets = ["sample.shock_duration=2e-5".to_string(), "flyer.thickness=0.01".to_string()];
    let err = load_scene(&reference(), &sets).unwrap_err().to_string();
    assert!(err.contains("sample.shock_duration") && err.contains("flyer.thickness"), "{err}");
    let sets = ["sample.shock_duration=-1".to_string()];
    let err = load_scene(&reference(), &sets).unwrap_err().to_string();
    assert!(err.contains("sample.shock_duration") && err.contains("-1"), "{err}");
}

/// `check` prints the expected timeline; the paper-scale scene's matches the
/// paper's: the shock enters the sample near 7 µs and leaves it near 14.8 µs.
#[test]
fn paper_scale_scene_has_the_papers_timeline() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/paper/reference.toml");
    let s = load_scene(&path, &["resolution.cppr=2.5".to_string()]).unwrap_or_else(|e| panic!("{e}")).0;
    let t = meso(&s).timeline();
    assert!((t.shock_in - 7.0e-6).abs() < 0.5e-6, "shock into the sample at {} s", t.shock_in);
    assert!((t.shock_out - 14.8e-6).abs() < 0.8e-6, "shock out of the sample at {} s", t.shock_out);
    // the paper-scale scene reads the vendored M-ANEOS table
    assert!(matches!(&s.materials[0].eos, EosSpec::Table { table } if table == "dunite-aneos"));
    let out = bin().arg("check").arg(&path).args(["--set", "resolution.cppr=2.5"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("timeline   shock into the sample") && text.contains("shock duration there"), "{text}");
}

/// A matrix table given as a file works like a shipped name; a missing one is an
/// error naming the key and the file.
#[test]
fn matrix_material_takes_a_table_file() {
    let table = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/maneos/dunite_.aneos");
    let s = scene(&[&format!("matrix.material=\"{}\"", table.display()), "resolution.cppr=2.5"]);
    assert!(meso(&s).shock_speed > 1900.0 && meso(&s).shock_speed < 2100.0, "{}", meso(&s).shock_speed);
    let sets = ["matrix.material=\"no/such/table.aneos\"".to_string()];
    let err = load_scene(&reference(), &sets).unwrap_err().to_string();
    assert!(err.contains("matrix.material") && err.contains("no/such/table.aneos"), "{err}");
}
