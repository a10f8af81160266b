//! The XDMF descriptors of a real run open as what they say: every `file.h5:/path`
//! the `.xmf` (fields) and the `_tracers.xmf2` (tracers) reference exists in the HDF5
//! file with the declared dimensions and number type, every hyperslab selects inside
//! its dataset, the mesh and attribute shapes agree with the grid, every attribute
//! carries its units, and every field and tracer sample of the file is listed.
//!
//! Two runs of the reference scene at 2.5 cells per mean radius: one ended by
//! `time.max_cycles` (a finished file, 2-D tracer histories), one stopped part-way
//! with `--stop-at` (a `.partial` file, 1-D tracer streams).

use hdf5_pure::{DType, File};
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(dir: &Path, extra: &[&str]) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mesoshock"));
    c.current_dir(dir).arg("run").arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reference.toml")).arg("--quiet");
    for s in ["resolution.cppr=2.5", "output.png=[]", "tracers.sample_every=7"] {
        c.args(["--set", s]);
    }
    let o = c.args(extra).output().unwrap();
    // 0 for a finished run; --stop-at ends with a checkpoint and its own code.
    assert!(o.status.code().is_some(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn dims(s: &str) -> Vec<u64> {
    s.split_whitespace().map(|d| d.parse().unwrap_or_else(|_| panic!("bad Dimensions {s:?}"))).collect()
}

fn attr<'a>(n: Node<'a, '_>, name: &str) -> &'a str {
    n.attribute(name).unwrap_or_else(|| panic!("<{}> without {name}", n.tag_name().name()))
}

fn items<'a, 'i>(n: Node<'a, 'i>) -> Vec<Node<'a, 'i>> {
    n.children().filter(|c| c.has_tag_name("DataItem")).collect()
}

/// Checks the references of one descriptor against the HDF5 files beside it.
struct Checker {
    dir: PathBuf,
    files: HashMap<String, File>,
    /// Datasets referenced, by path (for the completeness checks).
    seen: Vec<String>,
}

impl Checker {
    /// Checks a `DataItem` and its children; returns its dimensions.
    fn item(&mut self, n: Node) -> Vec<u64> {
        let d = dims(attr(n, "Dimensions"));
        match n.attribute("ItemType").unwrap_or("Uniform") {
            "HyperSlab" => {
                let kids = items(n);
                assert_eq!(kids.len(), 2, "a HyperSlab has a selection and a source");
                let sel: Vec<i64> = kids[0].text().unwrap().split_whitespace().map(|v| v.parse().unwrap()).collect();
                let source = self.item(kids[1]);
                let r = source.len();
                assert_eq!(dims(attr(kids[0], "Dimensions")), [3, r as u64]);
                let (start, stride, count) = (&sel[..r], &sel[r..2 * r], &sel[2 * r..]);
                for k in 0..r {
                    assert!(start[k] >= 0 && stride[k] >= 1 && count[k] >= 1, "selection {sel:?}");
                    assert!((start[k] + (count[k] - 1) * stride[k]) < source[k] as i64, "selection {sel:?} outside {source:?}");
                }
                assert_eq!(count.iter().product::<i64>() as u64, d.iter().product::<u64>(), "HyperSlab count {count:?} vs Dimensions {d:?}");
            }
            "Function" => {
                for k in items(n) {
                    assert_eq!(self.item(k), d, "Function argument dimensions");
                }
            }
            _ => match attr(n, "Format") {
                "XML" => {}
                "HDF" => self.hdf(n, &d),
                f => panic!("format {f}"),
            },
        }
        d
    }

    fn hdf(&mut self, n: Node, d: &[u64]) {
        let text = n.text().unwrap().trim();
        let (file, path) = text.split_once(':').unwrap_or_else(|| panic!("{text}: not file:/path"));
        assert!(!file.contains('/'), "{text}: the HDF5 file is referenced by its base name");
        let f = self.files.entry(file.to_string()).or_insert_with(|| File::open(self.dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}")));
        let ds = f.dataset(path.trim_start_matches('/')).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert_eq!(ds.shape().unwrap(), d, "{text}: shape");
        let want = match (attr(n, "NumberType"), n.attribute("Precision").unwrap_or("4")) {
            ("Float", "8") => DType::F64,
            ("Int", "8") => DType::I64,
            other => panic!("{text}: unexpected number type {other:?}"),
        };
        assert_eq!(ds.dtype().unwrap(), want, "{text}: type");
        self.seen.push(path.to_string());
    }
}

fn units(a: Node) -> String {
    let info = a.children().find(|c| c.has_tag_name("Information")).unwrap_or_else(|| panic!("attribute {} without units", attr(a, "Name")));
    assert_eq!(attr(info, "Name"), "units");
    attr(info, "Value").to_string()
}

/// The text of the XDMF file `xmf`, a fresh checker and the run file `h5`, both in `dir`.
fn open_pair(dir: &Path, xmf: &str, h5: &str) -> (String, Checker, File) {
    let text = std::fs::read_to_string(dir.join(xmf)).unwrap();
    (text, Checker { dir: dir.to_path_buf(), files: HashMap::new(), seen: Vec::new() }, File::open(dir.join(h5)).unwrap())
}

fn parse(text: &str) -> Document<'_> {
    Document::parse_with_options(text, ParsingOptions { allow_dtd: true, ..ParsingOptions::default() }).unwrap()
}

/// Checks `run.xmf` against `h5` (the run file's name in `dir`); returns its times.
fn check_fields(dir: &Path, xmf: &str, h5: &str) -> Vec<f64> {
    let (text, mut c, file) = open_pair(dir, xmf, h5);
    let doc = parse(&text);
    let nx = file.dataset("grid/x_cells").unwrap().shape().unwrap()[0];
    let ny = file.dataset("grid/y_cells").unwrap().shape().unwrap()[0];
    let collection = doc.descendants().find(|n| n.has_tag_name("Grid") && n.attribute("CollectionType") == Some("Temporal")).unwrap();
    let grids: Vec<Node> = collection.children().filter(|n| n.has_tag_name("Grid")).collect();
    let mut times = Vec::new();
    for g in &grids {
        let name = attr(*g, "Name");
        times.push(attr(g.children().find(|n| n.has_tag_name("Time")).unwrap(), "Value").parse::<f64>().unwrap());
        let topo = g.children().find(|n| n.has_tag_name("Topology")).unwrap();
        assert_eq!(attr(topo, "TopologyType"), "2DRectMesh");
        assert_eq!(dims(attr(topo, "Dimensions")), [ny + 1, nx + 1]);
        let geo = g.children().find(|n| n.has_tag_name("Geometry")).unwrap();
        assert_eq!(attr(geo, "GeometryType"), "VXVY");
        let xy: Vec<Vec<u64>> = items(geo).into_iter().map(|i| c.item(i)).collect();
        assert_eq!(xy, [vec![nx + 1], vec![ny + 1]]);
        let mut listed = Vec::new();
        for a in g.children().filter(|n| n.has_tag_name("Attribute")) {
            let want = match (attr(a, "Center"), attr(a, "AttributeType")) {
                ("Cell", "Scalar") => vec![ny, nx],
                ("Node", "Scalar") => vec![ny + 1, nx + 1],
                ("Node", "Vector") => vec![ny + 1, nx + 1, 3],
                other => panic!("attribute {other:?}"),
            };
            let it = items(a);
            assert_eq!(it.len(), 1);
            assert_eq!(c.item(it[0]), want, "{name}/{}", attr(a, "Name"));
            let path = it[0].text().unwrap().trim().split_once(':').unwrap().1.to_string();
            let ds = file.dataset(path.trim_start_matches('/')).unwrap();
            let stored = ds.attrs().unwrap().get("units").and_then(|u| u.as_str().map(str::to_string));
            assert_eq!(Some(units(a)), stored, "{path}: units");
            listed.push(attr(a, "Name").to_string());
        }
        // Every field of the snapshot is listed.
        let mut stored: Vec<String> = file.group(&format!("fields/{name}")).unwrap().datasets().unwrap();
        stored.sort();
        listed.sort();
        assert_eq!(listed, stored, "snapshot {name}");
        for must in ["density", "pressure", "vx", "vy", "velocity", "pressure_matrix", "vfrac_chondrule"] {
            assert!(listed.iter().any(|l| l == must), "snapshot {name} lists no {must}");
        }
    }
    assert!(times.windows(2).all(|w| w[0] < w[1]), "times {times:?}");
    let mut snaps = file.group("fields").unwrap().groups().unwrap();
    snaps.sort();
    assert_eq!(grids.iter().map(|g| attr(*g, "Name").to_string()).collect::<Vec<_>>(), snaps);
    times
}

/// Checks the tracer `.xmf2` against `h5`; returns its times.
fn check_tracers(dir: &Path, xmf: &str, h5: &str) -> Vec<f64> {
    let (text, mut c, file) = open_pair(dir, xmf, h5);
    let doc = parse(&text);
    let n = file.dataset("tracers/x0").unwrap().shape().unwrap()[0];
    let two_d = file.dataset("tracers/history/x").is_ok();
    let stored_times = file.dataset(if two_d { "tracers/history/time" } else { "tracers/stream/time" }).unwrap().read_f64().unwrap();
    let collection = doc.descendants().find(|n| n.has_tag_name("Grid") && n.attribute("CollectionType") == Some("Temporal")).unwrap();
    let mut times = Vec::new();
    for (k, g) in collection.children().filter(|n| n.has_tag_name("Grid")).enumerate() {
        times.push(attr(g.children().find(|n| n.has_tag_name("Time")).unwrap(), "Value").parse::<f64>().unwrap());
        let topo = g.children().find(|n| n.has_tag_name("Topology")).unwrap();
        assert_eq!((attr(topo, "TopologyType"), attr(topo, "NumberOfElements")), ("Polyvertex", n.to_string().as_str()));
        let geo = g.children().find(|n| n.has_tag_name("Geometry")).unwrap();
        assert_eq!(attr(geo, "GeometryType"), "X_Y_Z");
        for i in items(geo) {
            assert_eq!(c.item(i), [n]);
        }
        let mut names = Vec::new();
        for a in g.children().filter(|n| n.has_tag_name("Attribute")) {
            assert_eq!(attr(a, "Center"), "Node");
            let it = items(a);
            assert_eq!(c.item(it[0]), [n]);
            assert!(!units(a).is_empty());
            names.push(attr(a, "Name"));
            // A history attribute selects sample k: row k, or values k n .. (k+1) n.
            if it[0].attribute("ItemType") == Some("HyperSlab") {
                let sel: Vec<u64> = items(it[0])[0].text().unwrap().split_whitespace().map(|v| v.parse().unwrap()).collect();
                assert_eq!(sel[0], if two_d { k as u64 } else { k as u64 * n }, "sample {k}: selection {sel:?}");
            }
        }
        // The tracer's id to pick it out, and its peaks (written when the run ends or stops) to colour by.
        let peaks = ["peak_pressure", "peak_temperature", "time_of_peak_pressure", "time_of_peak_temperature"];
        assert_eq!(names, ["pressure", "temperature", "porosity", "id", "material", "plate"].into_iter().chain(peaks).collect::<Vec<_>>());
    }
    let base = if two_d { "/tracers/history/" } else { "/tracers/stream/" };
    let table = |p: &str| ["/tracers/id", "/tracers/material", "/tracers/plate"].contains(&p) || p.starts_with("/tracers/peak/");
    assert!(c.seen.iter().all(|p| p.starts_with(base) || table(p)), "{:?}", c.seen);
    assert_eq!(times, stored_times, "one grid per history sample, at its time");
    times
}

#[test]
fn descriptors_of_a_finished_run_reference_what_the_file_holds() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run(d, &["-o", "run.h5", "--set", "time.max_cycles=20"]);
    assert!(d.join("run.h5").exists());
    let snaps = check_fields(d, "run.xmf", "run.h5");
    let samples = check_tracers(d, "run_tracers.xmf2", "run.h5");
    assert_eq!(snaps.len(), 2);
    // Samples at cycles 0, 7, 14 and at the last snapshot (cycle 20, ended by max_cycles).
    assert_eq!(samples.len(), 4, "{samples:?}");
    assert_eq!(samples.last(), snaps.last(), "a tracer sample at the last snapshot");
}

#[test]
fn descriptors_of_a_stopped_run_reference_the_streams() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run(d, &["-o", "part.h5", "--set", "time.max_cycles=40", "--checkpoint-every", "10", "--stop-at", "15"]);
    assert!(d.join("part.h5.partial").exists());
    let text = std::fs::read_to_string(d.join("part.xmf")).unwrap();
    assert!(text.contains("part.h5.partial:/fields/000000/density"));
    check_fields(d, "part.xmf", "part.h5.partial");
    let samples = check_tracers(d, "part_tracers.xmf2", "part.h5.partial");
    assert_eq!(samples.len(), 3, "samples at cycles 0, 7, 14: {samples:?}");
}

/// A run ended by `time.max_cycles` on a sampling cycle has that sample once.
#[test]
fn no_duplicate_sample_when_the_last_cycle_was_sampled() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    run(d, &["-o", "run.h5", "--set", "time.max_cycles=21"]);
    let snaps = check_fields(d, "run.xmf", "run.h5");
    let samples = check_tracers(d, "run_tracers.xmf2", "run.h5");
    assert_eq!(samples.len(), 4, "samples at cycles 0, 7, 14, 21: {samples:?}");
    assert_eq!(samples.last(), snaps.last());
}

/// An existing tracer descriptor is refused without --force, like the `.xmf`.
#[test]
fn an_existing_tracer_descriptor_is_refused_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("run_tracers.xmf2"), b"keep").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mesoshock"))
        .current_dir(d)
        .arg("run")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/reference.toml"))
        .args(["--quiet", "-o", "run.h5", "--set", "resolution.cppr=2.5", "--set", "time.max_cycles=2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("run_tracers.xmf2 exists"), "{err}");
    assert_eq!(std::fs::read(d.join("run_tracers.xmf2")).unwrap(), b"keep");
}
