//! Read-only access to run files for the analysis commands: root attributes, the
//! tracer table, and tracer histories one time sample at a time, whether they are
//! stored as 2-D `/tracers/history/<q>` (time, tracer) or still as the 1-D
//! `/tracers/stream/<q>` of a long or interrupted run (layout in `tracers.rs`).
//! Reading one sample at a time keeps memory at a few rows of n tracers, whatever
//! the length of the run.

use hdf5_pure::{AttrValue, Dataset, File};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An open run file.
pub struct RunFile {
    pub path: PathBuf,
    file: File,
    attrs: HashMap<String, AttrValue>,
}

/// Per-tracer constants of `/tracers`.
#[derive(Clone, Debug, Default)]
pub struct TracerTable {
    /// Index into `material_names`.
    pub material: Vec<usize>,
    /// Index into `plate_names`.
    pub plate: Vec<usize>,
    pub material_names: Vec<String>,
    pub plate_names: Vec<String>,
    /// Starting position (m).
    pub x0: Vec<f64>,
    pub y0: Vec<f64>,
    /// Initial and final volume (m² per m of depth).
    pub volume0: Vec<f64>,
    pub volume: Vec<f64>,
    /// Peak pressure (Pa) and peak temperature (K) over the run.
    pub peak_pressure: Vec<f64>,
    pub peak_temperature: Vec<f64>,
}

impl TracerTable {
    pub fn len(&self) -> usize {
        self.material.len()
    }
    pub fn is_empty(&self) -> bool {
        self.material.is_empty()
    }
    /// Index of the material called `name`.
    pub fn material_index(&self, name: &str) -> Option<usize> {
        self.material_names.iter().position(|m| m == name)
    }
    /// Index of the plate called `name`.
    pub fn plate_index(&self, name: &str) -> Option<usize> {
        self.plate_names.iter().position(|p| p == name)
    }
}

/// The history quantities a run file holds per tracer and sample.
pub const HISTORY_QUANTITIES: [&str; 5] = ["x", "y", "pressure", "temperature", "porosity"];

/// Tracer histories, read one sample (all tracers at one time) at a time.
pub struct History<'f> {
    file: &'f RunFile,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Number of tracers per sample.
    pub n: usize,
    /// Whether the histories are 1-D streams (reshape to (nt, n)).
    streamed: bool,
}

impl RunFile {
    pub fn open(path: &Path) -> Result<Self, String> {
        let file = File::open(path).map_err(|e| format!("{}: cannot open as HDF5: {e}", path.display()))?;
        let attrs = file.root().attrs().map_err(|e| format!("{}: cannot read the root attributes: {e}", path.display()))?;
        Ok(RunFile { path: path.to_path_buf(), file, attrs })
    }

    fn err(&self, what: &str, e: impl std::fmt::Display) -> String {
        format!("{}: {what}: {e}", self.path.display())
    }

    /// A root attribute as a number (integer or float), if present.
    pub fn attr_f64(&self, name: &str) -> Option<f64> {
        match self.attrs.get(name)? {
            AttrValue::F64(v) => Some(*v),
            AttrValue::F32(v) => Some(f64::from(*v)),
            AttrValue::I64(v) => Some(*v as f64),
            AttrValue::U64(v) => Some(*v as f64),
            AttrValue::I32(v) => Some(f64::from(*v)),
            AttrValue::U32(v) => Some(f64::from(*v)),
            _ => None,
        }
    }

    /// A root attribute as text, if present.
    pub fn attr_str(&self, name: &str) -> Option<String> {
        self.attrs.get(name).and_then(AttrValue::as_str).map(str::to_string)
    }

    /// Whether the run finished (root attribute `complete = 1`).
    pub fn complete(&self) -> bool {
        self.attr_f64("complete") == Some(1.0)
    }

    fn dataset(&self, path: &str) -> Result<Dataset, String> {
        self.file.dataset(path).map_err(|e| self.err(&format!("dataset /{path}"), e))
    }

    /// A whole 1-D float dataset.
    pub fn read_f64(&self, path: &str) -> Result<Vec<f64>, String> {
        self.dataset(path)?.read_f64().map_err(|e| self.err(&format!("reading /{path}"), e))
    }

    fn read_index(&self, path: &str) -> Result<Vec<usize>, String> {
        let v = self.dataset(path)?.read_i64().map_err(|e| self.err(&format!("reading /{path}"), e))?;
        v.into_iter().map(|i| usize::try_from(i).map_err(|_| self.err(&format!("/{path}"), format!("negative index {i}")))).collect()
    }

    fn group_attr_list(&self, group: &str, name: &str) -> Result<Vec<String>, String> {
        let g = self.file.group(group).map_err(|e| self.err(&format!("group /{group}"), e))?;
        let a = g.attrs().map_err(|e| self.err(&format!("attributes of /{group}"), e))?;
        a.get(name).and_then(name_list).ok_or_else(|| self.err(&format!("/{group}"), format!("no text attribute `{name}`")))
    }

    /// A root attribute holding a list of names (see [`name_list`]), if present.
    pub fn attr_names(&self, name: &str) -> Option<Vec<String>> {
        self.attrs.get(name).and_then(name_list)
    }

    /// A root attribute holding numbers (integer or float, scalar or array), if present.
    pub fn attr_f64s(&self, name: &str) -> Option<Vec<f64>> {
        match self.attrs.get(name)? {
            AttrValue::F64Array(v) => Some(v.clone()),
            AttrValue::F32Array(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            AttrValue::I64Array(v) => Some(v.iter().map(|&x| x as f64).collect()),
            _ => self.attr_f64(name).map(|v| vec![v]),
        }
    }

    /// Cell-centre coordinates (m) of the grid along x and y.
    pub fn grid(&self) -> Result<(Vec<f64>, Vec<f64>), String> {
        Ok((self.read_f64("grid/x_cells")?, self.read_f64("grid/y_cells")?))
    }

    /// Node coordinates (m) of the grid.
    pub fn grid_nodes(&self) -> Result<(Vec<f64>, Vec<f64>), String> {
        Ok((self.read_f64("grid/x_nodes")?, self.read_f64("grid/y_nodes")?))
    }

    /// Whether the file holds the tracers' final volumes and peaks, which a run
    /// writes when it ends (finished, stopped or failed), not while it runs.
    pub fn has_final_tracers(&self) -> bool {
        self.file.dataset("tracers/volume").is_ok()
    }

    /// The tracer table, final volumes and peaks.
    pub fn tracers(&self) -> Result<TracerTable, String> {
        if !self.complete() && !self.has_final_tracers() {
            // The final volumes and peaks are written when a run ends, finished or
            // stopped; a run still going (or killed outright) has only its history.
            return Err(self.err(
                "tracers",
                "the run has not ended (complete = 0 and no final tracer volumes or peaks yet): they are written when it finishes \
                 or is stopped (SIGINT/SIGTERM, --stop-at)",
            ));
        }
        let t = TracerTable {
            material: self.read_index("tracers/material")?,
            plate: self.read_index("tracers/plate")?,
            material_names: self.group_attr_list("tracers", "material_names")?,
            plate_names: self.group_attr_list("tracers", "plate_names")?,
            x0: self.read_f64("tracers/x0")?,
            y0: self.read_f64("tracers/y0")?,
            volume0: self.read_f64("tracers/volume0")?,
            volume: self.read_f64("tracers/volume")?,
            peak_pressure: self.read_f64("tracers/peak/pressure")?,
            peak_temperature: self.read_f64("tracers/peak/temperature")?,
        };
        let n = t.len();
        for (name, len) in [
            ("plate", t.plate.len()),
            ("x0", t.x0.len()),
            ("y0", t.y0.len()),
            ("volume0", t.volume0.len()),
            ("volume", t.volume.len()),
            ("peak/pressure", t.peak_pressure.len()),
            ("peak/temperature", t.peak_temperature.len()),
        ] {
            if len != n {
                return Err(self.err(&format!("/tracers/{name}"), format!("{len} values for {n} tracers")));
            }
        }
        Ok(t)
    }

    /// The tracer histories of `n` tracers: the 2-D datasets if present, else the
    /// 1-D streams (only whole samples are used).
    pub fn history(&self, n: usize) -> Result<History<'_>, String> {
        let streamed = self.file.dataset("tracers/history/x").is_err();
        let base = if streamed { "tracers/stream" } else { "tracers/history" };
        let mut time = self.read_f64(&format!("{base}/time"))?;
        for q in HISTORY_QUANTITIES {
            let shape = self.dataset(&format!("{base}/{q}"))?.shape().map_err(|e| self.err(&format!("shape of /{base}/{q}"), e))?;
            let samples = if streamed { shape[0] as usize / n.max(1) } else { shape[0] as usize };
            if !streamed && shape.get(1).copied() != Some(n as u64) {
                return Err(self.err(&format!("/{base}/{q}"), format!("shape {shape:?}, expected (nt, {n})")));
            }
            time.truncate(samples);
        }
        if time.is_empty() {
            return Err(self.err("tracer histories", "no sample written"));
        }
        Ok(History { file: self, time, n, streamed })
    }
}

impl History<'_> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Quantity `q` (one of [`HISTORY_QUANTITIES`]) of every tracer at sample `k`.
    pub fn sample(&self, q: &str, k: usize) -> Result<Vec<f64>, String> {
        let f = self.file;
        let (path, start, rows) = if self.streamed { (format!("tracers/stream/{q}"), k * self.n, self.n) } else { (format!("tracers/history/{q}"), k, 1) };
        let v = f.dataset(&path)?.read_f64_rows(start as u64, rows as u64).map_err(|e| f.err(&format!("reading sample {k} of /{path}"), e))?;
        if v.len() != self.n {
            return Err(f.err(&format!("/{path}"), format!("sample {k} holds {} values for {} tracers", v.len(), self.n)));
        }
        Ok(v)
    }
}

/// A list of names stored as an attribute: an array of strings (what mesoshock
/// writes, `material_names`, `plate_names`, `plates`), or, as files written before
/// the arrays, one comma-joined string.
pub fn name_list(v: &AttrValue) -> Option<Vec<String>> {
    match v {
        AttrValue::VarLenStringArray(v) | AttrValue::StringArray(v) | AttrValue::VarLenAsciiStringArray(v) | AttrValue::AsciiStringArray(v) => Some(v.clone()),
        AttrValue::StringArraySized { values, .. } | AttrValue::AsciiStringArraySized { values, .. } => Some(values.clone()),
        other => other.as_str().map(|s| s.split(',').map(str::to_string).collect()),
    }
}

impl RunFile {
    /// Snapshot groups under `/fields`, in time order, with their times (s).
    pub fn snapshots(&self) -> Result<Vec<(String, f64)>, String> {
        let g = self.file.group("fields").map_err(|e| self.err("group /fields", e))?;
        let mut names = g.groups().map_err(|e| self.err("listing /fields", e))?;
        names.sort();
        names
            .into_iter()
            .map(|name| {
                let a = self.file.group(&format!("fields/{name}")).and_then(|g| g.attrs()).map_err(|e| self.err(&format!("/fields/{name}"), e))?;
                let time = match a.get("time") {
                    Some(AttrValue::F64(t)) => *t,
                    _ => return Err(self.err(&format!("/fields/{name}"), "no float attribute `time`")),
                };
                Ok((name, time))
            })
            .collect()
    }

    /// Whether snapshot `snap` holds field `name`.
    pub fn has_field(&self, snap: &str, name: &str) -> bool {
        self.file.dataset(&format!("fields/{snap}/{name}")).is_ok()
    }

    /// Cell field `name` of snapshot `snap` (ny × nx, row-major, row 0 at the bottom).
    pub fn field(&self, snap: &str, name: &str) -> Result<Vec<f64>, String> {
        self.read_f64(&format!("fields/{snap}/{name}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn name_lists_read_as_arrays_and_as_old_comma_joined_strings() {
        let names = vec!["none".to_string(), "flyer".into(), "sample".into()];
        assert_eq!(name_list(&AttrValue::VarLenStringArray(names.clone())), Some(names.clone()));
        assert_eq!(name_list(&AttrValue::StringArray(names.clone())), Some(names.clone()));
        assert_eq!(name_list(&AttrValue::String("none,flyer,sample".into())), Some(names.clone()));
        assert_eq!(name_list(&AttrValue::VarLenString("none,flyer,sample".into())), Some(names));
        // A one-element array is one name, even with a comma in it.
        assert_eq!(name_list(&AttrValue::VarLenStringArray(vec!["a,b".into()])), Some(vec!["a,b".to_string()]));
        assert_eq!(name_list(&AttrValue::F64(1.0)), None);
    }
}
