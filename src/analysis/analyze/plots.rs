//! Pictures of one analysed run: the final-state fields (`final_<field>.png`, the
//! viridis pictures of [`crate::output::png`]) and the final material layout.

use super::Options;
use crate::output::png::{field_image, material_image};
use crate::output::read::RunFile;
use std::path::{Path, PathBuf};

/// Fields drawn from the last snapshot, when the run file holds them.
const FINAL_FIELDS: [&str; 4] = ["pressure", "density", "porosity", "temperature_matrix"];

/// Writes every plot of the run at `path` into `dir` (created if missing); returns the files.
pub fn write_all(path: &Path, _o: &Options, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let f = RunFile::open(path)?;
    let mut written = Vec::new();
    written.extend(final_fields(&f, dir)?);
    Ok(written)
}

/// The last snapshot's fields and materials as pictures.
fn final_fields(f: &RunFile, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let snaps = f.snapshots()?;
    let Some((snap, _)) = snaps.last() else { return Ok(Vec::new()) };
    let (xc, yc) = f.grid()?;
    let (nx, ny) = (xc.len(), yc.len());
    let mut out = Vec::new();
    for name in FINAL_FIELDS.iter().filter(|n| f.has_field(snap, n)) {
        let values = f.field(snap, name)?;
        let p = dir.join(format!("final_{name}.png"));
        field_image(&values, nx, ny, None).save(&p)?;
        out.push(p);
    }
    let names: Vec<String> = ["matrix", "chondrule"].iter().filter(|m| f.has_field(snap, &format!("vfrac_{m}"))).map(|m| m.to_string()).collect();
    if !names.is_empty() {
        let vfrac = names.iter().map(|m| f.field(snap, &format!("vfrac_{m}"))).collect::<Result<Vec<_>, _>>()?;
        let p = dir.join("final_materials.png");
        material_image(&names, &vfrac, nx, ny, &[]).save(&p)?;
        out.push(p);
    }
    Ok(out)
}
