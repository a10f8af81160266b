//! Reading a scene: TOML syntax, overrides, schema, validation — each failure an
//! error that names the file, the key path, the value and what is allowed.

use super::impact::{PlanarImpactSpec, is_mesoscale};
use super::{Scene, apply_override, validate};
use std::fmt;
use std::path::Path;

/// A scene that cannot be used, with where and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The scene file as given on the command line.
    pub file: String,
    /// Dotted key path of the offending entry, when known.
    pub key: Option<String>,
    /// Line and column (1-based) for syntax errors.
    pub position: Option<(usize, usize)>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.position {
            write!(f, ":{l}:{c}")?;
        }
        if let Some(k) = &self.key {
            write!(f, ": {k}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    pub fn at(file: &str, key: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: file.to_string(), key: Some(key.into()), position: None, message: message.into() }
    }
}

/// The text of the scene file at `path`.
pub fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(path).map_err(|e| SceneError {
        file: path.display().to_string(),
        key: None,
        position: None,
        message: format!("cannot read the scene file: {e}"),
    })
}

/// A scene file as written: an ordinary scene, or the schema of a problem generator
/// that the `scenes` layer expands into one.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneSpec {
    Plain(Scene),
    PlanarImpact(Box<PlanarImpactSpec>),
}

/// Parses scene text (`file` only labels errors) with the `--set` style
/// `overrides` applied, into its schema; nothing is expanded or validated yet.
pub fn parse_spec(text: &str, file: &str, overrides: &[String]) -> Result<SceneSpec, SceneError> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let position = e.span().map(|s| line_col(text, s.start));
        SceneError { file: file.to_string(), key: None, position, message: format!("TOML syntax: {}", e.message().trim()) }
    })?;
    for ov in overrides {
        let (key, value) = ov.split_once('=').ok_or_else(|| SceneError {
            file: "--set".into(),
            key: None,
            position: None,
            message: format!("`{ov}` is not key.path=value"),
        })?;
        apply_override(&mut table, key.trim(), value.trim()).map_err(|m| SceneError {
            file: "--set".into(),
            key: Some(key.trim().to_string()),
            position: None,
            message: m,
        })?;
    }
    let schema_error = |e: serde_path_to_error::Error<toml::de::Error>| {
        let key = e.path().to_string();
        let message = plain_types(&with_suggestion(&e.inner().to_string()));
        SceneError { file: file.to_string(), key: (key != ".").then_some(key), position: None, message }
    };
    // A whole number written as a float (`1e3`, `100.0`) where the schema wants an
    // integer is taken as that integer: the scene is read again with it converted.
    // A bounded number of times: each pass converts one value.
    let mut passes = 0;
    loop {
        let result = if is_mesoscale(&table) {
            serde_path_to_error::deserialize(table.clone()).map(|s| SceneSpec::PlanarImpact(Box::new(s)))
        } else {
            serde_path_to_error::deserialize(table.clone()).map(SceneSpec::Plain)
        };
        match result {
            Err(e) if passes < 64 && whole_float_to_integer(&mut table, &e) => passes += 1,
            other => return other.map_err(|e| blame_overrides(schema_error(e), overrides)),
        }
    }
}

/// If `e` refuses a float where an integer is wanted and that float is a whole
/// number, makes it an integer in `table`; whether it did.
fn whole_float_to_integer(table: &mut toml::Table, e: &serde_path_to_error::Error<toml::de::Error>) -> bool {
    let msg = e.inner().to_string();
    let wants_integer = ["expected u", "expected i"].iter().any(|w| msg.contains(w));
    if !(msg.starts_with("invalid type: floating point") && wants_integer) {
        return false;
    }
    let mut cur = Some(table);
    let mut slot: Option<&mut toml::Value> = None;
    for seg in e.path().iter() {
        let next = match (seg, slot.take()) {
            (serde_path_to_error::Segment::Map { key }, None) => cur.take().and_then(|t| t.get_mut(key.as_str())),
            (serde_path_to_error::Segment::Map { key }, Some(toml::Value::Table(t))) => t.get_mut(key.as_str()),
            (serde_path_to_error::Segment::Seq { index }, Some(toml::Value::Array(a))) => a.get_mut(*index),
            _ => None,
        };
        match next {
            Some(v) => slot = Some(v),
            None => return false,
        }
    }
    match slot {
        Some(v @ toml::Value::Float(_)) => {
            let x = v.as_float().expect("a float");
            if x.fract() == 0.0 && x.abs() < 9.0e15 {
                *v = toml::Value::Integer(x as i64);
                true
            } else {
                false
            }
        }
        _ => false,
    }
}

/// serde's Rust type names in a message in words (`expected u64` → `expected a whole
/// number ≥ 0`), and its `floating point` in plain terms.
fn plain_types(msg: &str) -> String {
    let words = [
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("floating point `", "the number `"),
        ("invalid type: sequence", "invalid type: an array"),
        ("invalid type: map", "invalid type: a table"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
    ];
    let mut out = msg.to_string();
    for (rust, plain) in words {
        out = out.replace(rust, plain);
    }
    if msg.contains("floating point `") && ["expected u", "expected i"].iter().any(|w| msg.contains(w)) {
        out.push_str("; a whole number written as a float, such as 1e3, is accepted, this one is not whole");
    }
    out
}

/// An error at a key that a `--set` override gave is the override's, not the
/// file's: `file` becomes `--set`, and the message says which value was given.
pub fn blame_overrides(err: SceneError, overrides: &[String]) -> SceneError {
    let Some(key) = err.key.as_deref() else { return err };
    // serde writes array elements as `[i]`, overrides as `.i`.
    let key = key.replace('[', ".").replace(']', "");
    let given = overrides
        .iter()
        .rev()
        .filter_map(|ov| ov.split_once('='))
        .map(|(k, v)| (k.trim(), v.trim()))
        .find(|(k, _)| key == *k || key.starts_with(&format!("{k}.")));
    match given {
        Some((k, v)) => SceneError { file: "--set".into(), key: err.key.clone(), position: None, message: format!("{} (given `{k}={v}`)", err.message) },
        None => err,
    }
}

/// Validates a scene ready to run, with table paths resolved against `base_dir`, and
/// loads (and so checks) every table it names.
pub fn finish(mut scene: Scene, file: &str, base_dir: &Path) -> Result<Scene, SceneError> {
    validate(&scene).map_err(|(key, message)| SceneError::at(file, key, message))?;
    scene.base_dir = base_dir.to_path_buf();
    for (i, m) in scene.materials.iter().enumerate() {
        if let super::EosSpec::Table { table } = &m.eos {
            crate::eos::library::load(table, base_dir).map_err(|e| SceneError::at(file, format!("materials.{i}.eos.table"), e.to_string()))?;
        }
    }
    Ok(scene)
}

/// Parses and validates an ordinary scene (tables resolved against the current
/// directory). A planar-impact scene is refused: its expansion is a problem
/// generator, so it is read by `scenes::parse_scene`, which takes every scene.
pub fn parse_scene(text: &str, file: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    match parse_spec(text, file, overrides)? {
        SceneSpec::Plain(scene) => finish(scene, file, Path::new(".")).map_err(|e| blame_overrides(e, overrides)),
        SceneSpec::PlanarImpact(_) => {
            Err(SceneError::at(file, "impact", "a planar-impact scene is expanded by the scenes layer; read it with scenes::parse_scene"))
        }
    }
}

pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Adds "did you mean …?" to serde's unknown-field/variant messages.
pub(crate) fn with_suggestion(msg: &str) -> String {
    // toml appends "\nin `table`"; the key path already says where.
    let msg = msg.lines().next().unwrap_or("").trim().to_string();
    let Some(rest) = msg.strip_prefix("unknown field `").or_else(|| msg.strip_prefix("unknown variant `")) else {
        return msg;
    };
    let Some((bad, tail)) = rest.split_once('`') else { return msg };
    let candidates: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    let best = candidates.iter().map(|c| (strsim::damerau_levenshtein(bad, c), *c)).filter(|(d, c)| *d <= 2.max(c.len() / 3)).min();
    match best {
        Some((_, c)) => format!("{msg}; did you mean `{c}`?"),
        None => msg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[grid]
cells = [10, 2]
size = [1.0, 0.2]
[time]
end = 0.1
[[materials]]
name = "gas"
eos = { type = "ideal_gas", gamma = 1.4 }
[initial.background]
material = "gas"
density = 1.0
pressure = 1.0
"#;

    #[test]
    fn minimal_scene_parses() {
        let s = parse_scene(MINIMAL, "m.toml", &[]).unwrap();
        assert_eq!(s.grid.cells, [10, 2]);
        assert_eq!(s.time.cfl, 0.4);
    }

    #[test]
    fn misspelt_key_suggests_the_valid_one() {
        let text = MINIMAL.replace("size =", "sise =");
        let e = parse_scene(&text, "m.toml", &[]).unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("m.toml: grid"), "{s}");
        assert!(s.contains("did you mean `size`?"), "{s}");
    }

    #[test]
    fn override_changes_value_and_is_validated() {
        let s = parse_scene(MINIMAL, "m.toml", &["time.end=0.5".into()]).unwrap();
        assert_eq!(s.time.end, 0.5);
        let e = parse_scene(MINIMAL, "m.toml", &["initial.background.density=-1".into()]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("initial.background.density"));
        assert!(e.message.contains("-1"), "{}", e.message);
    }

    #[test]
    fn whole_floats_count_as_integers_and_override_errors_blame_the_override() {
        let set = |ov: &[&str]| parse_scene(MINIMAL, "m.toml", &ov.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        assert_eq!(set(&["time.max_cycles=1e3"]).unwrap().time.max_cycles, Some(1000));
        let in_file = MINIMAL.replace("end = 0.1", "end = 0.1\nmax_cycles = 250.0");
        assert_eq!(parse_scene(&in_file, "m.toml", &[]).unwrap().time.max_cycles, Some(250));
        let e = set(&["time.max_cycles=1.5"]).unwrap_err();
        assert_eq!((e.file.as_str(), e.key.as_deref()), ("--set", Some("time.max_cycles")), "{e}");
        assert!(e.message.contains("whole number") && e.message.contains("not whole") && e.message.contains("given `time.max_cycles=1.5`"), "{e}");
        let e = set(&["time.max_cycles=abc"]).unwrap_err().to_string();
        assert!(e.starts_with("--set: time.max_cycles: ") && e.contains("expected a whole number ≥ 0") && !e.contains("u64"), "{e}");
        let e = set(&["grid.cells=[10, 2.5]"]).unwrap_err().to_string();
        assert!(e.starts_with("--set: grid.cells[1]: ") && e.contains("given `grid.cells=[10, 2.5]`"), "{e}");
        // a validation error at an overridden key is the override's too
        let e = set(&["time.end=-1"]).unwrap_err();
        assert_eq!(e.file, "--set", "{e}");
        // an error elsewhere still names the file
        let bad = MINIMAL.replace("gamma = 1.4", "gamma = \"x\"");
        let e = parse_scene(&bad, "m.toml", &["time.end=0.2".into()]).unwrap_err();
        assert_eq!(e.file, "m.toml", "{e}");
        assert!(!e.message.contains("f64") && e.message.contains("expected a number"), "{e}");
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let e = parse_scene("[grid\ncells = 1", "bad.toml", &[]).unwrap_err();
        assert_eq!(e.position.map(|p| p.0), Some(1));
        assert!(e.to_string().starts_with("bad.toml:1:"));
    }

    #[test]
    fn option_strings_keep_their_spellings_and_bad_ones_name_key_value_and_choices() {
        let sets = ["numerics.first_sweep=y", "numerics.interface=donor_cell", "numerics.mixed_cell_closure=pressure_relaxation", "tracers.method=velocity"];
        let s = parse_scene(MINIMAL, "m.toml", &sets.map(String::from)).unwrap();
        let n = &s.numerics;
        let spelt = [n.first_sweep.as_str(), n.interface.as_str(), n.mixed_cell_closure.as_str(), s.tracers.as_ref().unwrap().method.as_str()];
        assert_eq!(spelt, ["y", "donor_cell", "pressure_relaxation", "velocity"]);
        for (key, allowed) in [
            ("numerics.first_sweep", "`x` or `y`"),
            ("numerics.interface", "`plic` or `donor_cell`"),
            ("numerics.mixed_cell_closure", "`equal_strain` or `pressure_relaxation`"),
            ("tracers.method", "`material` or `velocity`"),
        ] {
            let e = parse_scene(MINIMAL, "m.toml", &[format!("{key}=sideways")]).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key));
            assert!(e.message.contains("`sideways`") && e.message.contains(allowed), "{e}");
        }
    }

    #[test]
    fn a_planar_impact_scene_is_left_to_the_scenes_layer() {
        let text = "[impact]\nvelocity = 1000.0\n[sample]\nmatrix_abundance = 0.5\nwidth = 2e-3\n";
        assert!(matches!(parse_spec(text, "p.toml", &[]), Ok(SceneSpec::PlanarImpact(_))));
        let e = parse_scene(text, "p.toml", &[]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("impact"));
        assert!(e.message.contains("scenes::parse_scene"), "{e}");
    }

    #[test]
    fn unknown_eos_type_suggests() {
        let text = MINIMAL.replace("ideal_gas", "ideal_gass");
        let e = parse_scene(&text, "m.toml", &[]).unwrap_err();
        assert!(e.to_string().contains("did you mean `ideal_gas`?"), "{e}");
    }
}
