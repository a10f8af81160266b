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
        let message = with_suggestion(&e.inner().to_string());
        SceneError { file: file.to_string(), key: (key != ".").then_some(key), position: None, message }
    };
    if is_mesoscale(&table) {
        Ok(SceneSpec::PlanarImpact(Box::new(serde_path_to_error::deserialize(table).map_err(schema_error)?)))
    } else {
        Ok(SceneSpec::Plain(serde_path_to_error::deserialize(table).map_err(schema_error)?))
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
        SceneSpec::Plain(scene) => finish(scene, file, Path::new(".")),
        SceneSpec::PlanarImpact(_) => {
            Err(SceneError::at(file, "impact", "a planar-impact scene is expanded by the scenes layer; read it with scenes::parse_scene"))
        }
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Adds "did you mean …?" to serde's unknown-field/variant messages.
fn with_suggestion(msg: &str) -> String {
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
