//! Hostile input: property tests on the scene parser (random bytes and mutations of
//! the shipped scenes), on `--set key=value` overrides, and on the three EOS table
//! readers (truncations, corrupt and absurd headers). Every input must end in `Ok` or
//! a clear error, without a panic, within a time limit, and without an allocation
//! out of proportion to the input (the largest single allocation of the parsing
//! thread is measured by a counting global allocator). Then each size and overwrite
//! refusal of the command line: exit code 2 and a message naming the key or file.
//!
//! Case counts: `PROPTEST_CASES` (default 256 per property; the whole file runs in
//! about 5 s in release on 2 cores).

use mesoshock::eos::formats::{antab, ours, sesame};
use mesoshock::eos::table::{TableData, TableEos};
use mesoshock::scenes::parse_scene;
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// Records the largest single allocation request of each thread.
struct Counting;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = LARGEST.try_with(|m| m.set(m.get().max(layout.size())));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = LARGEST.try_with(|m| m.set(m.get().max(new_size)));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// What a hostile input did: its result as text, and the largest allocation (bytes).
struct Outcome {
    ok: bool,
    message: String,
    largest_allocation: usize,
}

/// Runs `f` on its own thread: a panic or a run past `limit` is a failure.
fn guarded(limit: Duration, f: impl FnOnce() -> Result<(), String> + Send + 'static) -> Result<Outcome, String> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        LARGEST.with(|m| m.set(0));
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let largest = LARGEST.with(|m| m.get());
        let _ = tx.send((r, largest));
    });
    match rx.recv_timeout(limit) {
        Ok((Ok(r), largest)) => Ok(Outcome { ok: r.is_ok(), message: r.err().unwrap_or_default(), largest_allocation: largest }),
        Ok((Err(p), _)) => {
            let what = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
            Err(format!("panicked: {what}"))
        }
        Err(_) => Err(format!("did not finish within {limit:?}")),
    }
}

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    ProptestConfig { cases: n, failure_persistence: None, ..ProptestConfig::default() }
}

const SCENES: [&str; 9] = [
    "configs/verification/sod_x.toml",
    "configs/verification/al_cu_impact.toml",
    "configs/verification/flyer_plate_al.toml",
    "configs/verification/noh_cylindrical.toml",
    "configs/verification/sedov_cylindrical.toml",
    "configs/verification/water_air.toml",
    "configs/reference.toml",
    "configs/planar_dunite_serpentine.toml",
    "configs/bench/cloverleaf.toml",
];

fn scene_text(k: usize) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENES[k % SCENES.len()])).unwrap()
}

/// Values that break naive code: huge, negative, non-finite, wrong types.
const NASTY: [&str; 16] =
    ["1e300", "-1", "nan", "inf", "-inf", "0", "1e9", "-0.0", "\"x\"", "[1, 2]", "true", "1e-300", "18446744073709551616", "1000000", "{ a = 1 }", "[]"];

#[derive(Clone, Debug)]
enum Edit {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (any::<usize>(), 0..NASTY.len()).prop_map(|(a, b)| Edit::ReplaceNumber(a, b)),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

/// Applies `e` to `text`; numbers are found as maximal runs of number characters.
fn apply(text: &str, e: &Edit) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    if lines.is_empty() {
        return String::new();
    }
    let n = lines.len();
    match *e {
        Edit::DeleteLine(i) => {
            lines.remove(i % n);
        }
        Edit::DuplicateLine(i) => {
            let l = lines[i % n].clone();
            lines.insert(i % n, l);
        }
        Edit::SwapLines(a, b) => lines.swap(a % n, b % n),
        Edit::ReplaceNumber(i, v) => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (s, t) = spans[i % spans.len()];
            return format!("{}{}{}", &text[..s], NASTY[v], &text[t..]);
        }
        Edit::Truncate(i) => {
            let mut cut = i % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            return text[..cut].to_string();
        }
    }
    lines.join("\n")
}

fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_') {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut t = i;
            while t < b.len() && (b[t].is_ascii_alphanumeric() || b".+-".contains(&b[t])) {
                t += 1;
            }
            out.push((s, t));
            i = t;
        } else {
            i += 1;
        }
    }
    out
}

/// A scene parse under guard, from the project root (relative table paths).
fn parse_guarded(text: String, sets: Vec<String>) -> Result<Outcome, String> {
    guarded(Duration::from_secs(20), move || parse_scene(&text, "hostile.toml", &sets).map(|_| ()).map_err(|e| e.to_string()))
}

/// The checks every rejected input's message must pass: one line naming the file.
fn clear(o: &Outcome, file: &str) -> Result<(), TestCaseError> {
    if !o.ok {
        prop_assert!(o.message.starts_with(file) || o.message.starts_with("--set"), "message does not name the file: {}", o.message);
        prop_assert!(!o.message.trim().is_empty() && !o.message.contains("panicked"), "{}", o.message);
    }
    Ok(())
}

/// Scene parsing allocates what the tables and chondrule layouts need, and nothing
/// that grows with a number written in the scene before that number is checked.
const SCENE_ALLOCATION_LIMIT: usize = 64 << 20;

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn random_bytes_as_a_scene(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let o = parse_guarded(text, Vec::new()).map_err(TestCaseError::fail)?;
        clear(&o, "hostile.toml")?;
    }

    #[test]
    fn mutated_shipped_scenes(k in 0..SCENES.len(), edits in proptest::collection::vec(edit(), 1..5)) {
        let mut text = scene_text(k);
        for e in &edits {
            text = apply(&text, e);
        }
        let o = parse_guarded(text, Vec::new()).map_err(TestCaseError::fail)?;
        clear(&o, "hostile.toml")?;
        prop_assert!(o.largest_allocation < SCENE_ALLOCATION_LIMIT, "allocated {} bytes at once", o.largest_allocation);
    }

    #[test]
    fn hostile_set_overrides(k in 0..SCENES.len(), sets in proptest::collection::vec(set_override(), 1..4)) {
        let o = parse_guarded(scene_text(k), sets).map_err(TestCaseError::fail)?;
        clear(&o, "hostile.toml")?;
        prop_assert!(o.largest_allocation < SCENE_ALLOCATION_LIMIT, "allocated {} bytes at once", o.largest_allocation);
    }
}

/// `--set` strings: real key paths (some with a damaged segment), nasty or random
/// values, and strings without `=` or with empty segments.
fn set_override() -> impl Strategy<Value = String> {
    const KEYS: [&str; 16] = [
        "grid.cells",
        "grid.cells.0",
        "grid.size.1",
        "time.end",
        "time.cfl",
        "resolution.cppr",
        "sample.matrix_abundance",
        "sample.width",
        "chondrules.diameter.0",
        "matrix.porosity",
        "materials.0.eos.gamma",
        "initial.regions.0.state.density",
        "initial.regions.99.state.density",
        "output.times",
        "tracers.sample_every",
        "numerics.init_subsamples",
    ];
    prop_oneof![
        (0..KEYS.len(), 0..NASTY.len()).prop_map(|(k, v)| format!("{}={}", KEYS[k], NASTY[v])),
        (0..KEYS.len(), "[ -~]{0,12}").prop_map(|(k, v)| format!("{}={v}", KEYS[k])),
        "[a-z0-9._=\\[\\]\" -]{0,30}",
        (0..KEYS.len()).prop_map(|k| format!("{}..x=1", KEYS[k])),
    ]
}

/// A small table cut from the shipped dunite table (every 10th density, every 6th
/// temperature node), valid, so each reader's own output is a good seed.
fn small_table() -> TableData {
    let full = mesoshock::eos::library::load_data("dunite").unwrap();
    let (ri, ti): (Vec<usize>, Vec<usize>) = ((0..full.rho.len()).step_by(10).collect(), (0..full.temp.len()).step_by(6).collect());
    let pick = |a: &[f64]| ti.iter().flat_map(|&t| ri.iter().map(move |&r| (t, r))).map(|(t, r)| a[t * full.rho.len() + r]).collect::<Vec<_>>();
    TableData {
        description: vec!["cut from dunite".into()],
        rho: ri.iter().map(|&r| full.rho[r]).collect(),
        temp: ti.iter().map(|&t| full.temp[t]).collect(),
        p: pick(&full.p),
        e: pick(&full.e),
        cs: pick(&full.cs),
        s: full.s.as_ref().map(|s| pick(s)),
        ..full
    }
}

#[derive(Clone, Copy, Debug)]
enum Reader {
    Ours,
    Antab,
    Sesame,
}

fn table_text(r: Reader) -> String {
    let t = small_table();
    match r {
        Reader::Ours => ours::to_string(&t),
        Reader::Antab => antab::to_string(&t),
        Reader::Sesame => sesame::std_to_string(&t),
    }
}

fn read_guarded(r: Reader, text: String) -> Result<Outcome, String> {
    guarded(Duration::from_secs(10), move || {
        let data = match r {
            Reader::Ours => ours::parse(&text, "t.mstab").map(|l| l.data),
            Reader::Antab => antab::parse(&text, "t.aneos").map(|l| l.data),
            Reader::Sesame => sesame::parse_pair(&text, "t.ses", None).map(|l| l.data),
        }
        .map_err(|e| e.to_string())?;
        TableEos::new(data, "t").map(|_| ()).map_err(|e| e.to_string())
    })
}

/// A reader may allocate a few times the text it reads, never what a header claims.
fn bounded(o: &Outcome, text_len: usize) -> Result<(), TestCaseError> {
    let limit = 64 * text_len + (1 << 20);
    prop_assert!(o.largest_allocation <= limit, "allocated {} bytes at once for {} bytes of table text", o.largest_allocation, text_len);
    Ok(())
}

fn reader() -> impl Strategy<Value = Reader> {
    prop_oneof![Just(Reader::Ours), Just(Reader::Antab), Just(Reader::Sesame)]
}

/// Header numbers that claim absurd sizes.
const SIZES: [&str; 8] = ["1e12", "999999999", "100000000", "-5", "nan", "0", "1", "4294967297"];

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn mutated_tables(r in reader(), edits in proptest::collection::vec(edit(), 1..4)) {
        let mut text = table_text(r);
        for e in &edits {
            text = apply(&text, e);
        }
        let len = text.len();
        let o = read_guarded(r, text).map_err(TestCaseError::fail)?;
        bounded(&o, len)?;
        if !o.ok {
            prop_assert!(o.message.starts_with("t"), "the error names the table: {}", o.message);
        }
    }

    /// The first few numbers of each layout are its sizes (n_rho/n_temp, nTem/nDen,
    /// NWDS/ND/NT): replacing them with absurd values, on a whole or a cut file.
    #[test]
    fn absurd_sizes_in_headers(r in reader(), which in 0usize..6, size in 0..SIZES.len(), cut in any::<bool>()) {
        let text = table_text(r);
        let spans = number_spans(&text);
        let (s, t) = spans[which.min(spans.len() - 1)];
        let mut text = format!("{}{}{}", &text[..s], SIZES[size], &text[t..]);
        if cut {
            text.truncate(text.len() / 3);
        }
        let len = text.len();
        let o = read_guarded(r, text).map_err(TestCaseError::fail)?;
        bounded(&o, len)?;
    }

    #[test]
    fn random_bytes_as_tables(r in reader(), bytes in proptest::collection::vec(any::<u8>(), 0..3000)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let len = text.len();
        let o = read_guarded(r, text).map_err(TestCaseError::fail)?;
        prop_assert!(!o.ok);
        bounded(&o, len)?;
    }
}

/// Headers claiming up to 10⁹ nodes over a few lines of data: refused as truncated
/// or implausible, with no allocation of the claimed size.
#[test]
fn claimed_sizes_are_checked_against_the_file() {
    let ours_text = |nr: &str, nt: &str| {
        format!("#MSTAB 1\nunits = SI\nn_rho = {nr}\nn_temp = {nt}\nt_ref = 300\nrho_ref = 3000\np_ref = 1e5\nentropy = no\n[rho]\n1 2 3\n")
    };
    let cases = [
        (Reader::Ours, ours_text("100000000", "2")),
        (Reader::Ours, ours_text("100000000", "5")),
        (Reader::Ours, ours_text("3", "100000000")),
        (Reader::Antab, "#ANTAB\n999999999 999999999\n1 2 3\n".to_string()),
        (Reader::Antab, "#ANTAB\n100000000 5\n1 2 3\n".to_string()),
        (Reader::Sesame, "INDEX MATID = 1 NWDS = 1000000000000\n1\nRECORD TYPE = 301 NWDS = 999999999999\n100000 100000 1 2\n".to_string()),
    ];
    for (r, text) in cases {
        let len = text.len();
        let o = read_guarded(r, text.clone()).unwrap();
        assert!(!o.ok, "{r:?} accepted {text}");
        assert!(o.largest_allocation < 1 << 20, "{r:?}: allocated {} bytes for {len} bytes of text: {}", o.largest_allocation, o.message);
    }
}

/// The shipped tables read back through each layout (the seeds above are valid).
#[test]
fn unmutated_seeds_are_accepted() {
    for r in [Reader::Ours, Reader::Antab, Reader::Sesame] {
        let o = read_guarded(r, table_text(r)).unwrap();
        assert!(o.ok, "{r:?}: {}", o.message);
    }
    for k in 0..SCENES.len() {
        let o = parse_guarded(scene_text(k), Vec::new()).unwrap();
        assert!(o.ok, "{}: {}", SCENES[k], o.message);
    }
}

fn mesoshock(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mesoshock")).current_dir(dir).args(args).output().unwrap()
}

fn refused(o: &std::process::Output, words: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "expected `{w}` in: {err}");
    }
}

fn config(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(name).display().to_string()
}

/// Sizes that cannot fit are refused before anything large is allocated, naming the
/// key, the value and the limit.
#[test]
fn absurd_sizes_are_refused_with_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sod = config("configs/verification/sod_x.toml");
    let reference = config("configs/reference.toml");
    refused(&mesoshock(d, &["check", &sod, "--set", "grid.cells=[100000,10000]"]), &["grid.cells", "[100000, 10000]", "at most"]);
    refused(&mesoshock(d, &["check", &sod, "--set", "grid.cells=[1000000000,1]"]), &["grid.cells", "at most"]);
    refused(&mesoshock(d, &["check", &sod, "--set", "grid.cells=[-4,1]"]), &["grid.cells"]);
    refused(&mesoshock(d, &["check", &reference, "--set", "resolution.cppr=1e5"]), &["resolution", "cells", "at most"]);
    refused(&mesoshock(d, &["check", &reference, "--set", "sample.width=100", "--set", "resolution.cppr=0.01"]), &["sample.width", "chondrules", "at most"]);
    // A memory estimate above this machine's memory (about 90 GB for these 1e8
    // cells), within the cell limit; only where the machine has less than that.
    let mem_total_gb = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| m.lines().find(|l| l.starts_with("MemTotal:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok()))
        .map(|kib| kib * 1024.0 / 1e9);
    if mem_total_gb.is_some_and(|gb| gb < 80.0) {
        refused(&mesoshock(d, &["run", &reference, "--set", "resolution.cppr=300", "-o", "x.h5"]), &["resolution", "GB of memory"]);
        assert!(!d.join("x.h5.partial").exists());
    }
}

/// A chondrule set that cannot be placed ends with a clear message, not a hang.
#[test]
fn impossible_chondrule_sets_end_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let reference = config("configs/reference.toml");
    for sets in [
        ["sample.matrix_abundance=0.0", "chondrules.diameter=[0.9e-3, 1e-3]"],
        ["sample.matrix_abundance=1e-9", "sample.width=1e-3"],
        ["sample.matrix_abundance=0.05", "chondrules.diameter=[1e-3, 1e-3]"],
    ] {
        let t0 = std::time::Instant::now();
        let mut args = vec!["check", reference.as_str()];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = mesoshock(d, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(t0.elapsed() < Duration::from_secs(30), "{sets:?} took {:?}", t0.elapsed());
        assert!(matches!(o.status.code(), Some(0) | Some(2)), "{sets:?}: {err}");
        if o.status.code() == Some(2) {
            assert!(err.starts_with("error: ") && err.contains("sample.") || err.contains("chondrules."), "{sets:?}: {err}");
        }
    }
}

/// Every command that writes a file refuses an existing path without --force, and
/// writes it with --force.
#[test]
fn existing_outputs_are_not_overwritten_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sod = config("configs/verification/sod_x.toml");
    let short = ["--set", "grid.cells=[40,2]"];
    let with = |base: &[&str], extra: &[&str]| -> Vec<String> { base.iter().chain(extra).map(|s| s.to_string()).collect() };
    let run = |args: Vec<String>| mesoshock(d, &args.iter().map(String::as_str).collect::<Vec<_>>());

    std::fs::write(d.join("out.h5"), b"keep").unwrap();
    refused(&run(with(&["run", &sod, "-o", "out.h5", "--quiet"], &short)), &["out.h5 exists", "--force"]);
    assert_eq!(std::fs::read(d.join("out.h5")).unwrap(), b"keep");
    // The XDMF file beside it.
    std::fs::write(d.join("side.xmf"), b"keep").unwrap();
    refused(&run(with(&["run", &sod, "-o", "side.h5", "--quiet"], &short)), &["side.xmf exists", "--force"]);
    assert_eq!(std::fs::read(d.join("side.xmf")).unwrap(), b"keep");
    let o = run(with(&["run", &sod, "-o", "side.h5", "--quiet", "--force"], &short));
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    // PNG pictures of the snapshots.
    std::fs::write(d.join("pic_pressure_000000.png"), b"keep").unwrap();
    refused(&run(with(&["run", &sod, "-o", "pic.h5", "--quiet", "--set", "output.png=[\"pressure\"]"], &short)), &["pic_pressure_000000.png exists"]);
    // setup --png, eos build, eos convert.
    std::fs::write(d.join("layout.png"), b"keep").unwrap();
    refused(&mesoshock(d, &["setup", &sod, "--png", "layout.png"]), &["layout.png exists"]);
    std::fs::write(d.join("t.mstab"), b"keep").unwrap();
    refused(&mesoshock(d, &["eos", "build", "dunite", "-o", "t.mstab"]), &["t.mstab exists"]);
    refused(&mesoshock(d, &["eos", "convert", "dunite", "t.mstab", "--format", "mstab"]), &["t.mstab exists"]);
    assert_eq!(std::fs::read(d.join("t.mstab")).unwrap(), b"keep");
}
