//! `mesoshock sweep`: 3 velocities × 2 seeds of the tiny scene run from one
//! command, stop part-way (`--limit`, and a point left as `.partial`), resume
//! without redoing finished points, and collect one CSV with a row per run and
//! the seed spread per point.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_mesoshock");
const SWEEP: &str = "configs/sweeps/tiny_velocity_seeds.toml";

fn sweep(dir: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(BIN).args(["sweep", SWEEP, "-o"]).arg(dir).args(extra).output().unwrap()
}

fn names() -> Vec<String> {
    let mut v = Vec::new();
    for vel in ["1000.0", "1500.0", "2000.0"] {
        for seed in [1, 2] {
            v.push(format!("impact.velocity_{vel}__seed_{seed}"));
        }
    }
    v
}

fn csv(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(str::to_string).collect()).collect())
}

#[test]
fn sweep_runs_resumes_and_collects_the_seed_spread() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("runs");

    // The commands for a batch system: one per point, each with its own seed and file.
    let p = sweep(&out, &["--print-commands"]);
    assert!(p.status.success());
    let cmds = String::from_utf8(p.stdout).unwrap();
    assert_eq!(cmds.lines().count(), 6, "{cmds}");
    for n in names() {
        assert_eq!(cmds.lines().filter(|l| l.contains(&format!("{n}.h5"))).count(), 1, "{n}");
    }
    assert!(cmds.lines().all(|l| l.contains(" run ") && l.contains("--set impact.velocity=") && l.contains("--set seed=")));

    // First call stops after two runs.
    let first = sweep(&out, &["--jobs", "2", "--limit", "2"]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let done: Vec<String> = names().into_iter().filter(|n| out.join(format!("{n}.json")).exists()).collect();
    assert_eq!(done.len(), 2, "{done:?}");
    let mtimes: Vec<_> = done.iter().map(|n| std::fs::metadata(out.join(format!("{n}.h5"))).unwrap().modified().unwrap()).collect();
    assert_eq!(csv(&out).1.iter().filter(|r| r[0] == "run").count(), 2);
    // A point killed mid-run leaves a `.partial` file; the resumed sweep must redo it.
    let killed = names().into_iter().find(|n| !done.contains(n)).unwrap();
    std::fs::write(out.join(format!("{killed}.h5.partial")), b"interrupted").unwrap();

    let second = sweep(&out, &["--jobs", "2"]);
    let log = String::from_utf8_lossy(&second.stderr).to_string();
    assert!(second.status.success(), "{log}");
    for (n, t) in done.iter().zip(&mtimes) {
        assert!(log.contains(&format!("skipped {n} ")), "{log}");
        assert!(!log.contains(&format!("ran {n} ")), "{log}");
        assert_eq!(std::fs::metadata(out.join(format!("{n}.h5"))).unwrap().modified().unwrap(), *t, "{n} was redone");
    }
    assert_eq!(log.matches("mesoshock: sweep: ran ").count(), 4, "{log}");
    assert!(!out.join(format!("{killed}.h5.partial")).exists());
    let file_log = std::fs::read_to_string(out.join("sweep.log")).unwrap();
    assert_eq!(file_log.matches("ran ").count(), 6, "{file_log}");

    // One row per run, then the mean and sample σ over the two seeds per velocity.
    let (header, rows) = csv(&out);
    let col = |k: &str| header.iter().position(|h| h == k).unwrap_or_else(|| panic!("no column {k}"));
    let runs: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "run").collect();
    assert_eq!(runs.len(), 6);
    for key in [
        "v_i",
        "A_mi",
        "phi_mi",
        "phi_bi",
        "A_mf",
        "phi_mf",
        "phi_mf_sd",
        "phi_bf",
        "P_sh",
        "T_bf",
        "T_bp",
        "P_mp",
        "P_mp_sd",
        "T_mf",
        "T_mp",
        "P_cp",
        "T_cf",
        "T_cp",
    ] {
        assert!(runs.iter().all(|r| r[col(key)].parse::<f64>().is_ok_and(f64::is_finite)), "{key}");
    }
    let num = |r: &Vec<String>, k: &str| r[col(k)].parse::<f64>().unwrap();
    for (point, vel) in [("0", 1000.0), ("1", 1500.0), ("2", 2000.0)] {
        let members: Vec<_> = runs.iter().filter(|r| r[col("point")] == point).collect();
        assert_eq!(members.len(), 2);
        assert!(members.iter().all(|r| num(r, "v_i") == vel && num(r, "impact.velocity") == vel));
        assert_ne!(num(members[0], "A_mi"), num(members[1], "A_mi"), "the two seeds should give different layouts");
        let mean = rows.iter().find(|r| r[0] == "seed_mean" && r[1] == point).unwrap();
        let sd = rows.iter().find(|r| r[0] == "seed_sd" && r[1] == point).unwrap();
        for key in ["P_sh", "phi_mf", "T_mf", "A_mf"] {
            let (a, b) = (num(members[0], key), num(members[1], key));
            let (m, s) = (num(mean, key), num(sd, key));
            assert!((m - 0.5 * (a + b)).abs() <= 1e-12 * m.abs(), "{key}: mean {m} of {a}, {b}");
            // Sample σ (n − 1) of two values: |a − b| / √2.
            assert!((s - (a - b).abs() / 2f64.sqrt()).abs() <= 1e-9 * s.abs().max(1e-300), "{key}: sd {s} of {a}, {b}");
        }
    }
    // The bulk shock pressure grows with the impact velocity.
    let p_sh = |point: &str| num(rows.iter().find(|r| r[0] == "seed_mean" && r[1] == point).unwrap(), "P_sh");
    assert!(p_sh("0") < p_sh("1") && p_sh("1") < p_sh("2"));

    // Nothing left to do: no commands, no runs.
    let p = sweep(&out, &["--print-commands"]);
    assert!(String::from_utf8(p.stdout).unwrap().trim().is_empty());
}

/// A results.csv with seeds feeds every consumer: each takes the run rows (or, for the
/// meteorite plot, the seed means with their σ), says so on stderr, and none of them
/// reads a σ row as a run. Two velocities × two seeds of the tiny scene (~1 s a run).
#[test]
fn sweep_with_seeds_feeds_plot_fit_and_equilibrate() {
    let dir = tempfile::tempdir().unwrap();
    let scene = std::fs::canonicalize("configs/sweeps/tiny_scene.toml").unwrap();
    let file = dir.path().join("seeds.toml");
    let text = format!("[base]\nscene = {:?}\n[sweep]\nseeds = [1, 2]\n[sweep.vary]\nimpact.velocity = [1000.0, 2000.0]\n", scene.display().to_string());
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("runs");
    let o = Command::new(BIN).arg("sweep").arg(&file).arg("-o").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results = out.join("results.csv");
    let (header, rows) = csv(&out);
    let col = |k: &str| header.iter().position(|h| h == k).unwrap();
    let num = |r: &Vec<String>, k: &str| r[col(k)].parse::<f64>().unwrap();
    let kinds: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(kinds, ["run", "run", "run", "run", "seed_mean", "seed_sd", "seed_mean", "seed_sd"]);
    let runs: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "run").collect();
    let run_lines = ["line 2", "line 3", "line 4", "line 5"];
    let run = |k: &str| -> Vec<f64> { runs.iter().map(|r| num(r, k)).collect() };
    let mesoshock = |args: &[&str]| {
        let o = Command::new(BIN).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(0), "mesoshock {args:?}: {err}");
        (String::from_utf8_lossy(&o.stdout).to_string(), err)
    };
    let r = results.to_str().unwrap();
    let runs_note = format!("{r}: using the 4 run rows; left out 2 seed_mean and 2 seed_sd rows");

    // plot meteorites: the two seed means, each with the σ of its two layouts
    let png = dir.path().join("m.png");
    let (_, err) = mesoshock(&["plot", "meteorites", r, "-o", png.to_str().unwrap()]);
    assert!(err.contains(&format!("{r}: using the 2 seed_mean rows; left out 4 run and 2 seed_sd rows")), "{err}");
    assert!(err.contains("(2 seed means)"), "{err}");
    let table = mesoshock::analysis::results_table::ResultsTable::load(&results).unwrap();
    let (pts, _) = mesoshock::plot::meteorites::select_points(&table, None).unwrap();
    let phi = run("phi_bf");
    for (k, (p, v)) in pts.iter().zip([1000.0, 2000.0]).enumerate() {
        assert_eq!(p.v_i, Some(v));
        let (a, b) = (phi[2 * k], phi[2 * k + 1]);
        assert!((p.porosity - 50.0 * (a + b)).abs() < 1e-9, "{p:?} from {a}, {b}");
        let sd = 100.0 * (a - b).abs() / 2f64.sqrt();
        assert!((p.porosity_sd.unwrap() - sd).abs() < 1e-9 * sd.max(1e-12), "{p:?}: σ {sd}");
    }
    let (_, err) = mesoshock(&["plot", "meteorites", r, "-o", png.to_str().unwrap(), "--force", "--rows", "runs"]);
    assert!(err.contains(&runs_note) && err.contains("(4 runs)"), "{err}");

    // fit compaction: the four runs (it stopped at a σ row's v_i = 0 before)
    let (json, err) = mesoshock(&["fit", "compaction", r, "--json"]);
    assert!(err.contains(&runs_note), "{err}");
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["row_kind"], "run");
    let fitted = doc["rows"].as_array().unwrap();
    assert_eq!(fitted.iter().map(|x| x["source"].as_str().unwrap().to_string()).collect::<Vec<_>>(), run_lines.map(|l| format!("{r}: {l}")));
    assert_eq!(fitted.iter().map(|x| x["v_i"].as_f64().unwrap()).collect::<Vec<_>>(), run("v_i"));
    assert!(doc["kappa"].as_f64().is_some_and(|k| k > 0.0 && k <= 1.5), "{doc}");

    // equilibrate: one equilibration per run by default, per point with seed-means
    let eq = |extra: &[&str]| {
        let mut a = vec!["equilibrate", "--from", r, "--length", "1e-3", "--kappa0", "7e-7", "--json"];
        a.extend_from_slice(extra);
        let (json, err) = mesoshock(&a);
        (serde_json::from_str::<serde_json::Value>(&json).unwrap(), err)
    };
    let (doc, err) = eq(&[]);
    assert!(err.contains(&runs_note), "{err}");
    let res = doc["results"].as_array().unwrap();
    assert_eq!(res.iter().map(|x| x["source"].as_str().unwrap()).collect::<Vec<_>>(), run_lines);
    assert_eq!(res.iter().map(|x| x["A_mf"].as_f64().unwrap()).collect::<Vec<_>>(), run("A_mf"));
    assert!(res.iter().all(|x| x["t_eq"].as_f64().is_some_and(|t| t > 0.0)));
    let (doc, err) = eq(&["--rows", "seed-means"]);
    assert!(err.contains("using the 2 seed_mean rows"), "{err}");
    let res = doc["results"].as_array().unwrap();
    let a = run("A_mf");
    assert_eq!(res.len(), 2);
    for (k, x) in res.iter().enumerate() {
        assert!((x["A_mf"].as_f64().unwrap() - 0.5 * (a[2 * k] + a[2 * k + 1])).abs() < 1e-12, "{x}");
    }
}

#[test]
fn bad_sweep_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = std::fs::canonicalize("configs/sweeps/tiny_scene.toml").unwrap();
    for (body, needle) in [
        ("[sweep]\nmode = \"zip\"\n[sweep.vary]\nimpact.velocity = [1.0, 2.0]\nseed = [1]\n", "zip needs equal lengths"),
        ("[sweep]\nmode = \"diagonal\"\n", "sweep.mode: `diagonal`"),
        ("[sweep]\nseeds = [1, 1]\n", "sweep.seeds: 1 is listed twice"),
        ("[sweep]\nsedes = [1]\n", "unknown field `sedes`"),
        ("[sweep]\nmdoe = \"zip\"\n", "bad.toml:4:1: unknown field `mdoe`, expected one of `mode`, `seeds`, `vary`; did you mean `mode`?"),
        ("[sweep.vary]\nimpact.velocty = [3.0]\n", "did you mean `velocity`?"),
        ("[sweep.vary]\nimpact.velocity = 3.0\n", "sweep.vary.impact.velocity: expected a non-empty list"),
        ("[sweep.vary]\nimpact.velocty = [3.0]\n", "impact.velocty"),
    ] {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, format!("[base]\nscene = {:?}\n{body}", scene.display().to_string())).unwrap();
        let out = Command::new(BIN).arg("sweep").arg(&path).arg("-o").arg(dir.path().join("o")).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(needle), "{body}: {err}");
    }
}
