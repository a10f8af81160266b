//! Tracers in the HDF5 run file (layout in docs/data.md §2.3 and the README):
//!
//! ```text
//! /tracers            id, material, plate, x0, y0 (m), volume0 (m²/m), mass (kg/m);
//!                     attrs count, method, material_names, plate_names
//! /tracers/history    time (nt) s; x, y (m), pressure (Pa), temperature (K),
//!                     porosity (nt, n): one row per sample, chunked and compressed
//! /tracers/peak       pressure, time_of_peak_pressure, temperature,
//!                     time_of_peak_temperature (n); /tracers/volume (n) at the end
//! ```
//!
//! During the run each history quantity streams into a 1-D dataset
//! `/tracers/stream/<q>` (time-major, n values per sample, appended at every sample,
//! so memory does not grow with the run); when the run ends each stream becomes the
//! 2-D `/tracers/history/<q>`, one quantity at a time, up to 64 Mi values each
//! (larger histories keep their 1-D streams). A run stopped part-way keeps the
//! streams (reshape to (nt, n)) with the peaks so far.

use super::hdf5::{MAX_CHUNK_DIM, OutputError, RunWriter, TracerEntries, chunk_2d};
use crate::tracers::Tracers;
use hdf5_pure::{AttrValue, Group, MaxExtent};

/// History quantities: (name, unit).
const HISTORY: [(&str, &str); 5] = [("x", "m"), ("y", "m"), ("pressure", "Pa"), ("temperature", "K"), ("porosity", "1")];

/// Chunk length of a 1-D history stream: about one sample, within the HDF5 limit
/// on chunk dimensions ([`MAX_CHUNK_DIM`]).
fn stream_chunk(n: usize) -> u64 {
    n.clamp(1024, MAX_CHUNK_DIM) as u64
}

/// Writes the tracer table and creates the empty history streams.
pub fn write_table(w: &mut RunWriter, t: &Tracers, material_names: &[String], plate_names: &[&str]) -> Result<(), OutputError> {
    let n = t.len();
    *w.tracer_entries_mut() = Some(TracerEntries { n, times: Vec::new(), two_d: false, peaks: false });
    w.edit("writing the tracer table", |root| {
        root.create_group_with("tracers", |g| {
            g.set_attr("count", AttrValue::I64(n as i64));
            g.set_attr("method", AttrValue::VarLenString(t.motion.name().into()));
            // Arrays of variable-length UTF-8 strings: h5py reads them as lists of str.
            // (Files written before this held one comma-joined string; `read.rs` reads both.)
            g.set_attr("material_names", AttrValue::VarLenStringArray(material_names.to_vec()));
            g.set_attr("plate_names", AttrValue::VarLenStringArray(plate_names.iter().map(|p| p.to_string()).collect()));
        })?;
        int_dataset(root, "tracers/id", &(0..n as i64).collect::<Vec<_>>(), "1")?;
        int_dataset(root, "tracers/material", &t.material.iter().map(|&m| m as i64).collect::<Vec<_>>(), "index into material_names")?;
        int_dataset(root, "tracers/plate", &t.plate.iter().map(|&p| p as i64).collect::<Vec<_>>(), "index into plate_names")?;
        for (name, data, unit) in
            [("x0", &t.x0, "m"), ("y0", &t.y0, "m"), ("volume0", &t.volume0, "m^2 per m of depth"), ("mass", &t.mass, "kg per m of depth")]
        {
            f64_dataset(root, &format!("tracers/{name}"), data, unit)?;
        }
        root.create_group("tracers/stream")?;
        create_streams(root, n, &[], &|_| Vec::new())
    })
}

/// Creates `/tracers/stream/time` holding `times` and each history stream holding
/// `values(q)`.
fn create_streams(root: &Group, n: usize, times: &[f64], values: &dyn Fn(&str) -> Vec<f64>) -> Result<(), hdf5_pure::Error> {
    root.create_dataset("tracers/stream/time", |b| {
        b.with_f64_data(times)
            .with_shape(&[times.len() as u64])
            .with_maxshape(&[MaxExtent::Unlimited])
            .with_chunks(&[256])
            .set_attr("units", AttrValue::VarLenString("s".into()));
    })?;
    for (q, unit) in HISTORY {
        let data = values(q);
        root.create_dataset(&format!("tracers/stream/{q}"), |b| {
            b.with_f64_data(&data)
                .with_shape(&[data.len() as u64])
                .with_maxshape(&[MaxExtent::Unlimited])
                .with_chunks(&[stream_chunk(n)])
                .with_shuffle()
                .with_deflate(1)
                .set_attr("units", AttrValue::VarLenString(unit.into()))
                .set_attr("layout", AttrValue::VarLenString(format!("time-major: reshape to (-1, {n})")));
        })?;
    }
    Ok(())
}

/// Prepares the tracer records of an interrupted run file for a restart from a
/// checkpoint that had written `samples` history samples of `n` tracers: the streams
/// are cut back to those samples and the peaks and final volumes an aborted run
/// wrote are removed (the finished run writes them again).
pub fn resume(w: &mut RunWriter, samples: u64, n: usize) -> Result<(), OutputError> {
    w.edit("cutting the tracer streams back to the checkpoint", |root| {
        let stored = root.dataset("tracers/stream/time")?.shape()?[0];
        if stored < samples {
            return Err(hdf5_pure::Error::Shape(format!("the run file holds {stored} tracer samples, fewer than the checkpoint's {samples}")));
        }
        for extra in ["tracers/peak", "tracers/volume"] {
            if root.group(extra).is_ok() || root.dataset(extra).is_ok() {
                root.delete(extra)?;
            }
        }
        if stored == samples {
            return Ok(());
        }
        let prefix = |path: &str, rows: u64| -> Result<Vec<f64>, hdf5_pure::Error> {
            if rows == 0 { Ok(Vec::new()) } else { root.dataset(path)?.read_f64_rows(0, rows) }
        };
        let times = prefix("tracers/stream/time", samples)?;
        let mut kept = Vec::new();
        for (q, _) in HISTORY {
            kept.push((q, prefix(&format!("tracers/stream/{q}"), samples * n as u64)?));
        }
        root.delete("tracers/stream")?;
        root.create_group("tracers/stream")?;
        create_streams(root, n, &times, &|q| kept.iter().find(|k| k.0 == q).map(|k| k.1.clone()).unwrap_or_default())
    })?;
    let mut times = Vec::new();
    w.edit("reading the tracer sample times", |root| {
        times = root.dataset("tracers/stream/time")?.read_f64()?;
        Ok(())
    })?;
    *w.tracer_entries_mut() = Some(TracerEntries { n, times, two_d: false, peaks: false });
    w.refresh_xdmf()
}

/// Appends one sample (model time `time`) of every tracer's history.
pub fn append_sample(w: &mut RunWriter, t: &Tracers, time: f64) -> Result<(), OutputError> {
    w.edit("appending a tracer sample", |root| {
        root.dataset("tracers/stream/time")?.append_staged(|a| {
            a.append(&[time]);
        })?;
        for (q, data) in [("x", &t.x), ("y", &t.y), ("pressure", &t.pressure), ("temperature", &t.temperature), ("porosity", &t.porosity)] {
            root.dataset(&format!("tracers/stream/{q}"))?.append_staged(|a| {
                a.append(data);
            })?;
        }
        Ok(())
    })?;
    if let Some(e) = w.tracer_entries_mut() {
        e.times.push(time);
    }
    Ok(())
}

/// Whether the last history sample written is at model time `time` exactly.
pub fn sampled_at(w: &RunWriter, time: f64) -> bool {
    w.tracer_entries().and_then(|e| e.times.last()).is_some_and(|&t| t.to_bits() == time.to_bits())
}

/// Writes the peaks and final volumes; when `complete`, turns each stream into the
/// 2-D `/tracers/history/<q>` (nt, n).
pub fn finish(w: &mut RunWriter, t: &Tracers, complete: bool) -> Result<(), OutputError> {
    w.edit("writing the tracer peaks", |root| {
        root.create_group("tracers/peak")?;
        for (name, data, unit) in [
            ("pressure", &t.peak_pressure, "Pa"),
            ("time_of_peak_pressure", &t.peak_pressure_time, "s"),
            ("temperature", &t.peak_temperature, "K"),
            ("time_of_peak_temperature", &t.peak_temperature_time, "s"),
        ] {
            f64_dataset(root, &format!("tracers/peak/{name}"), data, unit)?;
        }
        f64_dataset(root, "tracers/volume", &t.volume, "m^2 per m of depth")
    })?;
    if let Some(e) = w.tracer_entries_mut() {
        e.peaks = true;
    }
    if !complete {
        return Ok(());
    }
    let n = t.len();
    w.edit("writing the tracer times", |root| {
        let time = root.dataset("tracers/stream/time")?.read_f64()?;
        root.create_group("tracers/history")?;
        f64_dataset(root, "tracers/history/time", &time, "s")
    })?;
    let samples = w_samples(w)?;
    if samples.saturating_mul(n) > MAX_2D_ELEMENTS {
        // Too large to rebuild in memory: the 1-D streams stay, with their layout.
        return Ok(());
    }
    for (q, unit) in HISTORY {
        w.edit(&format!("writing the tracer history of {q}"), |root| {
            let flat = root.dataset(&format!("tracers/stream/{q}"))?.read_f64()?;
            let nt = if n > 0 { flat.len() / n } else { 0 };
            root.create_dataset(&format!("tracers/history/{q}"), |b| {
                b.with_f64_data(&flat).with_shape(&[nt as u64, n as u64]);
                if nt > 0 && n > 0 {
                    b.with_chunks(&chunk_2d(nt, n, nt)).with_shuffle().with_deflate(1);
                }
                b.set_attr("units", AttrValue::VarLenString(unit.into())).set_attr("dimensions", AttrValue::VarLenString("(time, tracer)".into()));
            })?;
            root.delete(&format!("tracers/stream/{q}"))
        })?;
    }
    w.edit("closing the tracer streams", |root| root.delete("tracers/stream"))?;
    if let Some(e) = w.tracer_entries_mut() {
        e.two_d = true;
    }
    Ok(())
}

/// Largest history (samples × tracers, per quantity) turned into a 2-D dataset at the
/// end of a run: 64 Mi values, 512 MiB, read back one quantity at a time. A longer
/// history stays as its 1-D stream (`/tracers/stream/<q>`, reshape to (-1, n)).
const MAX_2D_ELEMENTS: usize = 1 << 26;

/// Number of history samples written so far.
fn w_samples(w: &RunWriter) -> Result<usize, OutputError> {
    let mut nt = 0;
    w.edit("counting the tracer samples", |root| {
        nt = root.dataset("tracers/stream/time")?.shape()?[0] as usize;
        Ok(())
    })?;
    Ok(nt)
}

fn f64_dataset(root: &Group, path: &str, data: &[f64], unit: &str) -> Result<(), hdf5_pure::Error> {
    root.create_dataset(path, |b| {
        b.with_f64_data(data).with_shape(&[data.len() as u64]).set_attr("units", AttrValue::VarLenString(unit.into()));
    })
    .map(|_| ())
}

fn int_dataset(root: &Group, path: &str, data: &[i64], unit: &str) -> Result<(), hdf5_pure::Error> {
    root.create_dataset(path, |b| {
        b.with_i64_data(data).with_shape(&[data.len() as u64]).set_attr("units", AttrValue::VarLenString(unit.into()));
    })
    .map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::hdf5::Provenance;
    use crate::tracers::Motion;

    fn tracers(n: usize) -> Tracers {
        let v = |f: fn(usize) -> f64| (0..n).map(f).collect::<Vec<f64>>();
        Tracers {
            motion: Motion::Material,
            record: crate::tracers::Record::Material,
            record_viscosity: false,
            x: v(|k| k as f64),
            y: v(|k| -(k as f64)),
            material: vec![0; n],
            plate: vec![0; n],
            x0: v(|k| k as f64),
            y0: v(|k| -(k as f64)),
            mass: v(|_| 1.0),
            volume0: v(|_| 1.0),
            volume: v(|_| 1.0),
            pressure: v(|k| 1e9 + k as f64),
            temperature: v(|k| 300.0 + k as f64),
            porosity: v(|_| 0.5),
            peak_pressure: v(|k| 1e9 + k as f64),
            peak_pressure_time: v(|_| 0.0),
            peak_temperature: v(|k| 300.0 + k as f64),
            peak_temperature_time: v(|_| 0.0),
        }
    }

    /// Largest chunk dimension of each chunked dataset under `group`.
    fn chunk_dims(path: &std::path::Path, names: &[&str]) -> Vec<(String, u32)> {
        let f = hdf5_reader::Hdf5File::open(path).unwrap();
        names.iter().map(|q| (q.to_string(), f.dataset(q).unwrap().chunks().expect("chunked").into_iter().max().unwrap())).collect()
    }

    /// With more tracers than 65 535 (one history row), neither the streams of a run
    /// in progress nor the final 2-D histories have a chunk dimension that HDF5
    /// would encode in 3 bytes (see `MAX_CHUNK_DIM`), and the history reads back.
    #[test]
    fn tracer_chunks_stay_within_two_byte_dimensions() {
        let n = 70_000;
        let t = tracers(n);
        let dir = tempfile::tempdir().unwrap();
        let mut w = RunWriter::create(&dir.path().join("t.h5"), &Provenance::default(), &[0.0, 1.0], &[0.0, 1.0], false).unwrap();
        write_table(&mut w, &t, &["m".into()], &["p"]).unwrap();
        for time in [0.0, 1.0, 2.0] {
            append_sample(&mut w, &t, time).unwrap();
        }
        for (q, dim) in chunk_dims(w.partial_path(), &["tracers/stream/x", "tracers/stream/pressure"]) {
            assert!(dim as usize <= MAX_CHUNK_DIM && dim <= 0xFFFF, "{q}: chunk dimension {dim}");
        }
        finish(&mut w, &t, true).unwrap();
        for (q, dim) in chunk_dims(w.partial_path(), &["tracers/history/x", "tracers/history/pressure", "tracers/history/porosity"]) {
            assert!(dim as usize <= MAX_CHUNK_DIM && dim <= 0xFFFF, "{q}: chunk dimension {dim}");
        }
        let f = hdf5_reader::Hdf5File::open(w.partial_path()).unwrap();
        let ds = f.dataset("tracers/history/pressure").unwrap();
        assert_eq!(ds.shape(), [3, n as u64]);
        let mut p = vec![0.0; 3 * n];
        ds.read_into(&mut p).unwrap();
        assert!((0..3).all(|r| (0..n).all(|k| p[r * n + k] == t.pressure[k])));
    }

    /// A run file written by the writers reads back through `RunFile`: the tracer
    /// table's name lists (arrays of strings) and root attributes.
    #[test]
    fn tracer_names_and_root_lists_read_back() {
        use crate::output::hdf5::RunSummary;
        let dir = tempfile::tempdir().unwrap();
        let mut w = RunWriter::create(&dir.path().join("r.h5"), &Provenance::default(), &[0.0, 1.0], &[0.0, 1.0], false).unwrap();
        w.set_root_attrs(
            "test",
            &[
                ("plates".into(), AttrValue::VarLenStringArray(vec!["flyer".into(), "sample".into()])),
                ("plate_x_flyer".into(), AttrValue::F64Array(vec![-1.0, 0.0])),
            ],
        )
        .unwrap();
        let t = tracers(3);
        write_table(&mut w, &t, &["matrix".into(), "chondrule".into()], &["none", "flyer"]).unwrap();
        append_sample(&mut w, &t, 0.0).unwrap();
        finish(&mut w, &t, true).unwrap();
        let out = w.finish(&RunSummary::default(), &Default::default()).unwrap();
        let f = crate::output::read::RunFile::open(&out).unwrap();
        let table = f.tracers().unwrap();
        assert_eq!(table.material_names, ["matrix", "chondrule"]);
        assert_eq!(table.plate_names, ["none", "flyer"]);
        assert_eq!(table.plate_index("flyer"), Some(1));
        assert_eq!(f.attr_names("plates").unwrap(), ["flyer", "sample"]);
        assert_eq!(f.attr_f64s("plate_x_flyer").unwrap(), [-1.0, 0.0]);
    }
}
