//! Scaffolding the integration tests share: scenes and solvers from text or from the
//! shipped configs, the command line, run-file readers and bitwise state comparison.
//! Each test file takes what it needs (`#[path = "support/common.rs"] mod common;`).
#![allow(dead_code)]

use mesoshock::hydro::Solver;
use mesoshock::hydro::materials::MaterialState;
use mesoshock::scenes::parse_scene;
use mesoshock::setup;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A path inside the repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The solver of a scene given as TOML text, with `--set` style overrides.
pub fn solver(text: &str, overrides: &[&str]) -> Solver {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    setup::solver(&parse_scene(text, "test.toml", &overrides).unwrap())
}

/// The solver of a shipped scene (path from the repository root), with overrides.
pub fn shipped_solver(path: &str, overrides: &[&str]) -> Solver {
    let text = std::fs::read_to_string(repo(path)).unwrap();
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    setup::solver(&parse_scene(&text, path, &overrides).unwrap())
}

/// The mesoshock binary, ready for arguments.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mesoshock"))
}

/// Runs mesoshock with `args`: (exit code, stdout, stderr).
pub fn mesoshock(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// Runs mesoshock with `args` in directory `dir`.
pub fn mesoshock_in(dir: &Path, args: &[&str]) -> Output {
    bin().current_dir(dir).args(args).output().unwrap()
}

/// A scalar attribute of a run file's root group.
pub fn root_attribute<T: hdf5_reader::H5Type>(file: &hdf5_reader::Hdf5File, name: &str) -> T {
    file.root_group().unwrap().attribute(name).unwrap().read_scalar::<T>().unwrap()
}

/// Every f64 element of a run file's dataset, flattened.
pub fn read_f64(file: &hdf5_reader::Hdf5File, path: &str) -> Vec<f64> {
    let ds = file.dataset(path).unwrap();
    let n: usize = ds.shape().iter().product::<u64>() as usize;
    let mut v = vec![0.0f64; n];
    ds.read_into(&mut v).unwrap();
    v
}

/// Every dataset of a run file by path, as raw 64-bit patterns (f64 by `to_bits`).
pub fn dataset_bits(path: &Path) -> Vec<(String, Vec<u64>)> {
    let f = hdf5_reader::Hdf5File::open(path).unwrap();
    let mut out = Vec::new();
    let mut stack = vec![String::new()];
    while let Some(g) = stack.pop() {
        let group = if g.is_empty() { f.root_group().unwrap() } else { f.group(&g).unwrap() };
        let (groups, sets) = group.member_names().unwrap();
        stack.extend(groups.iter().map(|n| format!("{g}/{n}")));
        for n in sets {
            let p = format!("{g}/{n}");
            let ds = f.dataset(&p).unwrap();
            let len = ds.shape().iter().product::<u64>() as usize;
            let mut v = vec![0.0f64; len];
            let bits = match ds.read_into(&mut v) {
                Ok(()) => v.iter().map(|x| x.to_bits()).collect(),
                Err(_) => {
                    let mut u = vec![0u64; len];
                    if ds.read_into(&mut u).is_err() {
                        let mut i = vec![0i64; len];
                        ds.read_into(&mut i).unwrap();
                        u = i.iter().map(|&x| x as u64).collect();
                    }
                    u
                }
            };
            out.push((p, bits));
        }
    }
    out.sort();
    out
}

/// Every level-0 field of a solver's state, cell and per material, as raw bits.
pub fn state_bits(s: &Solver) -> Vec<u64> {
    let st = &s.state;
    let mut fields: Vec<&[f64]> = vec![&st.density0, &st.energy0, &st.xvel0, &st.yvel0];
    if let Some(m) = &s.materials {
        for f in [
            MaterialState::volume_fraction,
            MaterialState::density,
            MaterialState::specific_energy,
            MaterialState::distension_field,
            MaterialState::volumetric_strain,
        ] {
            fields.extend((0..m.count()).map(|n| f(m, n)));
        }
    }
    fields.iter().flat_map(|f| f.iter().map(|x| x.to_bits())).collect()
}
