//! The vendored M-ANEOS tables shipped by name (`dunite-aneos`, `serpentine-aneos`):
//! they are the files of data/maneos/ byte for byte, parse to the same table, say where
//! they come from in `eos info`, work in `hugoniot`, and a serpentine-aneos matrix gets
//! the serpentine melt temperature.

use std::path::{Path, PathBuf};
use std::process::Command;

use mesoshock::config::EosSpec;
use mesoshock::eos::formats::read_table;
use mesoshock::eos::library::{self, ShippedFormat};
use mesoshock::scenes::load_scene;

const BIN: &str = env!("CARGO_BIN_EXE_mesoshock");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const ANEOS: [(&str, &str); 2] = [("dunite-aneos", "data/maneos/dunite_.aneos"), ("serpentine-aneos", "data/maneos/serpentine_.aneos")];

#[test]
fn aneos_tables_are_the_vendored_files() {
    let names = library::shipped_names();
    for (name, file) in ANEOS {
        assert!(names.contains(&name), "{name} not in {names:?}");
        let s = library::shipped(name).unwrap();
        assert_eq!((s.file, s.format), (file, ShippedFormat::Antab));
        let on_disk = std::fs::read(root().join(file)).unwrap();
        assert!(s.text.as_bytes() == on_disk.as_slice(), "{name}: embedded text differs from {file}");

        // Parsed by name = parsed from the file, apart from the provenance lines added.
        let by_name = library::load_data(name).unwrap();
        let from_file = read_table(&root().join(file)).unwrap();
        let n = from_file.description.len();
        assert_eq!(by_name.description[..n], from_file.description[..]);
        assert_eq!(&by_name.description[n..], s.provenance);
        assert_eq!(mesoshock::eos::table::TableData { description: from_file.description.clone(), ..by_name.clone() }, from_file);

        // The EOS by name is the table of the file: same nodes, same lookups.
        let eos = library::load(name, Path::new(".")).unwrap();
        assert_eq!(eos.data().rho, from_file.rho);
        assert_eq!(eos.source(), file);
        let (t_ref, rho_ref, _) = eos.reference();
        assert_eq!((t_ref, rho_ref), (298.0, if name.starts_with("dunite") { 3320.0 } else { 2500.0 }));
        let i = from_file.index(30, 70);
        assert_eq!(eos.state_rt(from_file.rho[70], from_file.temp[30]), (from_file.p[i], from_file.e[i], from_file.cs[i]));
    }
    // The analytic tables are unchanged by the new entries.
    let d = library::load_data("dunite").unwrap();
    assert_eq!(d.rho.len(), 303);
    assert!(library::shipped("dunite").unwrap().provenance.is_empty());
}

#[test]
fn eos_info_shows_the_provenance() {
    for (name, file) in ANEOS {
        let o = Command::new(BIN).args(["eos", "info", name]).output().unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let deck = if name.starts_with("dunite") { "data/maneos/input/dunite_.input" } else { "data/maneos/input/serpent.input" };
        for needle in [
            &format!("table: {name}") as &str,
            &format!("shipped table {name}: {file}"),
            "made with M-ANEOS",
            &format!("input deck: {deck}"),
            "licence: MIT (M-ANEOS, Copyright (c) 2019 M-ANEOS Developers)",
            "Permission is hereby granted",
            "principal Hugoniot",
        ] {
            assert!(out.contains(needle), "{name}: `{needle}` missing in:\n{out}");
        }
    }
    // Our own tables carry no foreign licence.
    let o = Command::new(BIN).args(["eos", "info", "dunite"]).output().unwrap();
    assert!(!String::from_utf8_lossy(&o.stdout).contains("M-ANEOS Developers"));
}

#[test]
fn hugoniot_runs_on_the_aneos_tables() {
    for (name, _) in ANEOS {
        let o = Command::new(BIN).args(["hugoniot", "--material", name, "--up", "1000"]).output().unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        // one data row at u_p = 1000 m/s with a shock speed above the particle speed
        let row: Vec<f64> = out
            .lines()
            .filter(|l| !l.starts_with('#'))
            .filter_map(|l| l.split_whitespace().map(|w| w.parse::<f64>().ok()).collect::<Option<Vec<f64>>>())
            .find(|v| !v.is_empty())
            .unwrap_or_else(|| panic!("{name}: no numeric row in:\n{out}"));
        assert!(row.iter().all(|v| v.is_finite()), "{name}: {row:?}");
        // up, Us, P (GPa): 1 km/s into dunite gives about 24 GPa, into serpentine less
        assert_eq!(row[0], 1000.0, "{name}: {row:?}");
        assert!(row[1] > 3000.0 && row[2] > 5.0 && row[2] < 40.0, "{name}: {row:?}");
        println!("{name}: {out}");
    }
}

#[test]
fn serpentine_aneos_matrix_gets_the_serpentine_melt_temperature() {
    let scene = root().join("configs/sweeps/tiny_scene.toml");
    for (material, melt) in [("serpentine-aneos", 1098.0), ("dunite-aneos", 1373.0), ("serpentine", 1098.0)] {
        let (s, _) = load_scene(&scene, &[format!("matrix.material=\"{material}\"")]).unwrap();
        assert_eq!(s.materials[0].eos, EosSpec::Table { table: material.into() });
        assert_eq!(s.materials[0].strength.as_ref().unwrap().melt_temperature, Some(melt), "{material}");
    }
}
