//! Problem generators (as Athena++ keeps `pgen/`): scene schemas that describe an
//! experiment rather than a grid are expanded here into an ordinary
//! [`Scene`](crate::config::Scene), which `config` then validates.
//!
//! Only the planar-impact mesoscale scene is one today ([`planar_impact`]): its
//! chondrule packing ([`packing`]), the initial solid state of its materials
//! ([`solid`]) and the wave-speed estimates that size its plates and end time
//! ([`waves`]) live beside it. This layer sits above `config` (whose schema it
//! reads) and below `setup`, which turns the scene into a solver.

pub mod packing;
pub mod planar_impact;
pub mod solid;
pub mod waves;

pub use solid::{T_INITIAL, initial_solid};
pub use waves::Timeline;

use crate::config::{Scene, SceneError, SceneSpec, finish, parse_spec, read_scene_text};
use std::path::Path;

/// Reads, overrides, expands and validates the scene at `path`; also returns its
/// text. `overrides` are `key.path=value` strings as given to `--set`.
pub fn load_scene(path: &Path, overrides: &[String]) -> Result<(Scene, String), SceneError> {
    let text = read_scene_text(path)?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let scene = parse_scene_in(&text, &path.display().to_string(), overrides, &base)?;
    Ok((scene, text))
}

/// Parses scene text (`file` only labels errors); table paths resolve against the
/// current directory.
pub fn parse_scene(text: &str, file: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    parse_scene_in(text, file, overrides, Path::new("."))
}

/// Parses scene text with table paths resolved against `base_dir`, expands a
/// problem generator's schema, and validates the result (loading every table).
pub fn parse_scene_in(text: &str, file: &str, overrides: &[String], base_dir: &Path) -> Result<Scene, SceneError> {
    let blame = |e| crate::config::blame_overrides(e, overrides);
    let scene = match parse_spec(text, file, overrides)? {
        SceneSpec::Plain(scene) => scene,
        SceneSpec::PlanarImpact(spec) => planar_impact::expand(&spec, file, base_dir).map_err(blame)?,
    };
    finish(scene, file, base_dir).map_err(blame)
}
