//! XDMF light-data descriptors for a run file, so ParaView (or VisIt) opens the
//! HDF5 snapshots and the tracer histories as time series.
//!
//! # `OUT.xmf`: the fields
//!
//! The grid is described as what it is, a 2-D `2DRectMesh` in the plane z = 0 whose
//! node coordinates are `/grid/x_nodes` and `/grid/y_nodes` (geometry `VXVY`). Checked
//! by hand with ParaView 5.11 (`pvpython`, every one of its three XDMF readers): it
//! opens as a `vtkRectilinearGrid` with x and y where they belong and is shown as a
//! *Surface* by default. The one-cell-thick `3DCoRectMesh` written before opened as an
//! *Outline*, and a `2DCoRectMesh` lands in the y–z plane (x = 0) in both the XDMF 2
//! and XDMF 3 readers, so neither is used.
//!
//! On that mesh cell fields `(ny, nx)` are `Cell` attributes and node fields
//! `(ny+1, nx+1)` (`vx`, `vy`) are `Node` attributes, each read with its own shape.
//! A node-vector field `(ny+1, nx+1, 3)` (`velocity`: vx, vy, 0) is a `Vector`
//! attribute: ParaView's Glyph and Stream Tracer take it as it is. (An XDMF `Function`
//! joining `vx` and `vy` would save the stored vector, but ParaView 5.11's XDMF 3
//! readers skip every `Function` item — "Skipping unrecognized array type [None]" —
//! and its XDMF 2 reader's `JOIN` misplaces values of arrays of a few thousand
//! elements, so the vector is stored.) Every attribute carries its units as
//! `<Information Name="units" Value="..."/>`: XDMF has no unit attribute, and readers
//! ignore `Information` they do not know.
//!
//! # `OUT_tracers.xmf2`: the tracers
//!
//! One `Polyvertex` grid per history sample, in a temporal collection; positions
//! (`X_Y_Z` geometry: the sample's row of `x`, of `y`, and z = 0, the plane of the
//! mesh, as the function `0*$0` of the x row), and attributes `pressure`,
//! `temperature`, `porosity` (the sample's rows) and `material`, `plate` (from the
//! tracer table), each a `HyperSlab` of the stored history: a row of the 2-D
//! `/tracers/history/<q>` (time, tracer) of a finished run, or a stretch of the 1-D
//! `/tracers/stream/<q>` while the run goes on or after it stopped part-way.
//!
//! These are in their own file because they need the XDMF 2 reader: ParaView 5.11's
//! XDMF 3 readers read no points from an `X_Y_Z` geometry (and crash on `X_Y`), and
//! positions stored interleaved for them would double the history's size. The
//! extension `.xmf2` is claimed by ParaView's "XDMF Reader" (the XDMF 2 one) alone,
//! so ParaView opens the file with it without asking. Two temporal collections in one
//! file would not do either: the XDMF 2 reader shows each collection only at its own
//! times, so the mesh would vanish at every tracer sample between snapshots. As two
//! files, ParaView shows each at its latest time at or before the animation time.
//!
//! Both files reference the HDF5 file by its base name only, so they can be moved
//! together with it.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::hdf5::Centring;

/// One snapshot as listed in the XDMF file: `(index, model time in s,
/// [(field name, centring)])`; `index` names the HDF5 group `/fields/NNNNNN`.
pub type SnapshotEntry = (usize, f64, Vec<(String, Centring)>);

/// Where the tracer histories of a run file are, for the tracer XDMF file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TracerEntries {
    /// Number of tracers.
    pub n: usize,
    /// Model time (s) of each history sample written so far.
    pub times: Vec<f64>,
    /// True once the histories are the 2-D `/tracers/history/<q>` (time, tracer);
    /// false while they are the 1-D `/tracers/stream/<q>` (time-major).
    pub two_d: bool,
    /// True once the peaks `/tracers/peak/*` are written (when the run ends).
    pub peaks: bool,
}

/// The history quantities listed as tracer attributes: (name, units).
const TRACER_HISTORY: [(&str, &str); 3] = [("pressure", "Pa"), ("temperature", "K"), ("porosity", "1")];

/// The per-tracer constants listed as tracer attributes: (name, units).
const TRACER_TABLE: [(&str, &str); 3] = [
    ("id", "tracer number: its column in /tracers/history/*"),
    ("material", "index into /tracers material_names"),
    ("plate", "index into /tracers plate_names"),
];

/// The peaks listed as tracer attributes once the run has written them: (attribute
/// name, dataset under /tracers/peak, units). ParaView colours the tracers by them.
const TRACER_PEAKS: [(&str, &str, &str); 4] = [
    ("peak_pressure", "pressure", "Pa"),
    ("peak_temperature", "temperature", "K"),
    ("time_of_peak_pressure", "time_of_peak_pressure", "s"),
    ("time_of_peak_temperature", "time_of_peak_temperature", "s"),
];

/// Writes `text` to `path` through a temporary file beside it renamed over it, so a
/// reader never sees a half-written descriptor.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let mut tmp_name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("XDMF path {} has no file name", path.display())))?
        .to_os_string();
    tmp_name.push(".tmp");
    let tmp_path = path.with_file_name(tmp_name);
    {
        let mut f = std::fs::File::create(&tmp_path)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp_path, path)
}

/// Writes `xmf_path`, an XDMF 3 temporal collection over `snapshots`.
///
/// * `h5_file_name` — the HDF5 file as it should be referenced from the `.xmf`,
///   normally its base name (e.g. `run.h5`), resolved by readers relative to
///   the `.xmf` file's directory.
/// * `x_nodes`, `y_nodes` — node coordinates in m (lengths `nx+1`, `ny+1`).
/// * `snapshots` — `(index, time in s, fields)` per snapshot, where `index`
///   names the HDF5 group `/fields/NNNNNN`.
/// * `units` — the units of each field by name (written as `Information`).
///
/// The text is written to a temporary file beside `xmf_path` and renamed over
/// it, so a reader never sees a half-written descriptor.
pub fn write_xdmf(
    xmf_path: &Path,
    h5_file_name: &str,
    x_nodes: &[f64],
    y_nodes: &[f64],
    snapshots: &[SnapshotEntry],
    units: &BTreeMap<String, String>,
) -> std::io::Result<()> {
    let text = xdmf_text(h5_file_name, x_nodes, y_nodes, snapshots, units)?;
    write_atomically(xmf_path, &text)
}

/// Writes `path`, the XDMF 2 temporal collection of the tracer samples (module docs).
pub fn write_tracer_xdmf(path: &Path, h5_file_name: &str, tracers: &TracerEntries) -> std::io::Result<()> {
    write_atomically(path, &tracer_xdmf_text(h5_file_name, tracers))
}

const HEADER: &str = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";

/// An HDF5 float64 data item.
fn hdf_f64(s: &mut String, indent: &str, dims: &str, h5: &str, path: &str) {
    let _ = writeln!(s, "{indent}<DataItem Dimensions=\"{dims}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{h5}:{path}</DataItem>");
}

/// The units of an attribute, as XDMF `Information`.
fn units_info(s: &mut String, indent: &str, unit: &str) {
    let _ = writeln!(s, "{indent}<Information Name=\"units\" Value=\"{}\"/>", xml_escape(unit));
}

/// Builds the field XDMF document text (see [`write_xdmf`]); exposed for tests and
/// for callers that want the text without touching the file system.
pub fn xdmf_text(
    h5_file_name: &str,
    x_nodes: &[f64],
    y_nodes: &[f64],
    snapshots: &[SnapshotEntry],
    units: &BTreeMap<String, String>,
) -> std::io::Result<String> {
    if x_nodes.len() < 2 || y_nodes.len() < 2 {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("XDMF for {h5_file_name}: grid needs at least 2 nodes per axis (got {} x {})", x_nodes.len(), y_nodes.len()),
        ));
    }
    let (nx, ny) = (x_nodes.len() - 1, y_nodes.len() - 1);
    let h5 = xml_escape(h5_file_name);

    // `write!` into a String cannot fail; the results are ignored with `let _`.
    let mut s = String::from(HEADER);
    s.push_str("<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n");
    s.push_str("  <Domain>\n");
    s.push_str("    <Grid Name=\"mesoshock\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (index, time, fields) in snapshots {
        let _ = writeln!(s, "      <Grid Name=\"{index:06}\" GridType=\"Uniform\">");
        let _ = writeln!(s, "        <Time Value=\"{}\"/>", num(*time));
        let _ = writeln!(s, "        <Topology TopologyType=\"2DRectMesh\" Dimensions=\"{} {}\"/>", ny + 1, nx + 1);
        s.push_str("        <Geometry GeometryType=\"VXVY\">\n");
        hdf_f64(&mut s, "          ", &(nx + 1).to_string(), &h5, "/grid/x_nodes");
        hdf_f64(&mut s, "          ", &(ny + 1).to_string(), &h5, "/grid/y_nodes");
        s.push_str("        </Geometry>\n");
        for (name, centring) in fields {
            let (kind, center, dims) = match centring {
                Centring::Cell => ("Scalar", "Cell", format!("{ny} {nx}")),
                Centring::Node => ("Scalar", "Node", format!("{} {}", ny + 1, nx + 1)),
                Centring::NodeVector => ("Vector", "Node", format!("{} {} 3", ny + 1, nx + 1)),
            };
            let esc = xml_escape(name);
            let _ = writeln!(s, "        <Attribute Name=\"{esc}\" AttributeType=\"{kind}\" Center=\"{center}\">");
            if let Some(unit) = units.get(name) {
                units_info(&mut s, "          ", unit);
            }
            hdf_f64(&mut s, "          ", &dims, &h5, &format!("/fields/{index:06}/{esc}"));
            s.push_str("        </Attribute>\n");
        }
        s.push_str("      </Grid>\n");
    }
    s.push_str("    </Grid>\n");
    s.push_str("  </Domain>\n");
    s.push_str("</Xdmf>\n");
    Ok(s)
}

/// Builds the tracer XDMF document text (see the module docs).
pub fn tracer_xdmf_text(h5_file_name: &str, t: &TracerEntries) -> String {
    let h5 = xml_escape(h5_file_name);
    let (n, nt) = (t.n, t.times.len());
    let ind = "          ";
    // The sample `k` of quantity `q`: a row of the 2-D history, or a stretch of the stream.
    let sample = |s: &mut String, indent: &str, q: &str, k: usize| {
        let (start_dims, select, source_dims, path) = if t.two_d {
            ("3 2", format!("{k} 0 1 1 1 {n}"), format!("{nt} {n}"), format!("/tracers/history/{q}"))
        } else {
            ("3 1", format!("{} 1 {n}", k * n), format!("{}", nt * n), format!("/tracers/stream/{q}"))
        };
        let _ = writeln!(s, "{indent}<DataItem ItemType=\"HyperSlab\" Dimensions=\"{n}\" Type=\"HyperSlab\">");
        let _ = writeln!(s, "{indent}  <DataItem Dimensions=\"{start_dims}\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">{select}</DataItem>");
        hdf_f64(s, &format!("{indent}  "), &source_dims, &h5, &path);
        let _ = writeln!(s, "{indent}</DataItem>");
    };
    let mut s = String::from(HEADER);
    s.push_str("<Xdmf Version=\"2.0\">\n");
    s.push_str("  <Domain>\n");
    s.push_str("    <Grid Name=\"tracers\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (k, time) in t.times.iter().enumerate() {
        let _ = writeln!(s, "      <Grid Name=\"tracers_{k:06}\" GridType=\"Uniform\">");
        let _ = writeln!(s, "        <Time Value=\"{}\"/>", num(*time));
        let _ = writeln!(s, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\"/>");
        s.push_str("        <Geometry GeometryType=\"X_Y_Z\">\n");
        sample(&mut s, ind, "x", k);
        sample(&mut s, ind, "y", k);
        let _ = writeln!(s, "{ind}<DataItem ItemType=\"Function\" Function=\"0*$0\" Dimensions=\"{n}\">");
        sample(&mut s, &format!("{ind}  "), "x", k);
        let _ = writeln!(s, "{ind}</DataItem>");
        s.push_str("        </Geometry>\n");
        for (q, unit) in TRACER_HISTORY {
            let _ = writeln!(s, "        <Attribute Name=\"{q}\" AttributeType=\"Scalar\" Center=\"Node\">");
            units_info(&mut s, ind, unit);
            sample(&mut s, ind, q, k);
            s.push_str("        </Attribute>\n");
        }
        for (q, unit) in TRACER_TABLE {
            let _ = writeln!(s, "        <Attribute Name=\"{q}\" AttributeType=\"Scalar\" Center=\"Node\">");
            units_info(&mut s, ind, unit);
            let _ = writeln!(s, "{ind}<DataItem Dimensions=\"{n}\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{h5}:/tracers/{q}</DataItem>");
            s.push_str("        </Attribute>\n");
        }
        for (name, q, unit) in TRACER_PEAKS.iter().filter(|_| t.peaks) {
            let _ = writeln!(s, "        <Attribute Name=\"{name}\" AttributeType=\"Scalar\" Center=\"Node\">");
            units_info(&mut s, ind, unit);
            hdf_f64(&mut s, ind, &n.to_string(), &h5, &format!("/tracers/peak/{q}"));
            s.push_str("        </Attribute>\n");
        }
        s.push_str("      </Grid>\n");
    }
    s.push_str("    </Grid>\n");
    s.push_str("  </Domain>\n");
    s.push_str("</Xdmf>\n");
    s
}

/// Formats a number in round-trip exponent notation (`1.5e-6`), which XDMF
/// readers parse with `strtod`.
fn num(v: f64) -> String {
    format!("{v:e}")
}

/// Escapes the five XML special characters for use in text and attributes.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields() -> Vec<(String, Centring)> {
        vec![
            ("density".to_string(), Centring::Cell),
            ("pressure".to_string(), Centring::Cell),
            ("vx".to_string(), Centring::Node),
            ("velocity".to_string(), Centring::NodeVector),
        ]
    }

    fn units() -> BTreeMap<String, String> {
        [("density", "kg/m^3"), ("pressure", "Pa"), ("vx", "m/s")].into_iter().map(|(a, b)| (a.to_string(), b.to_string())).collect()
    }

    #[test]
    fn grid_is_a_2d_rect_mesh_with_cell_node_and_vector_fields() {
        // nx = 3, ny = 2.
        let x = [1.0, 1.5, 2.0, 2.5];
        let y = [-1.0, -0.75, -0.5];
        let snaps = vec![(0, 0.0, fields()), (7, 2.5e-6, fields())];
        let t = xdmf_text("run.h5", &x, &y, &snaps, &units()).unwrap();
        assert!(t.contains("<Xdmf Version=\"3.0\""));
        assert!(t.contains("CollectionType=\"Temporal\""));
        assert_eq!(t.matches("TopologyType=\"2DRectMesh\" Dimensions=\"3 4\"").count(), 2);
        assert_eq!(t.matches("GeometryType=\"VXVY\"").count(), 2);
        assert!(t.contains("Dimensions=\"4\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/grid/x_nodes</DataItem>"), "{t}");
        assert!(t.contains("Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/grid/y_nodes</DataItem>"), "{t}");
        assert!(t.contains("<Time Value=\"0e0\"/>"));
        assert!(t.contains("<Time Value=\"2.5e-6\"/>"));
        assert!(t.contains("<DataItem Dimensions=\"2 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/fields/000000/density</DataItem>"));
        assert!(t.contains(">run.h5:/fields/000007/pressure</DataItem>"));
        assert_eq!(t.matches("Center=\"Cell\"").count(), 4);
        assert!(t.contains("<Attribute Name=\"vx\" AttributeType=\"Scalar\" Center=\"Node\">"));
        assert!(t.contains("<DataItem Dimensions=\"3 4\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/fields/000007/vx</DataItem>"));
        assert!(t.contains("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"));
        assert!(t.contains("<DataItem Dimensions=\"3 4 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/fields/000000/velocity</DataItem>"));
        assert_eq!(t.matches("<Information Name=\"units\" Value=\"kg/m^3\"/>").count(), 2);
        assert_eq!(t.matches("<Information Name=\"units\" Value=\"m/s\"/>").count(), 2);
        // No units known for `velocity` here: no Information for it.
        assert_eq!(t.matches("<Information").count(), 6);
    }

    #[test]
    fn names_are_escaped() {
        let t = xdmf_text("a&b.h5", &[0.0, 1.0, 3.0], &[0.0, 1.0], &[(0, 0.0, fields())], &BTreeMap::new()).unwrap();
        assert!(t.contains(">a&amp;b.h5:/grid/x_nodes</DataItem>"));
        assert!(t.contains(">a&amp;b.h5:/fields/000000/density</DataItem>"));
    }

    #[test]
    fn tracers_are_hyperslabs_of_the_stream_or_the_history() {
        let mut tr = TracerEntries { n: 5, times: vec![0.0, 1e-7, 2e-7], two_d: false, peaks: false };
        let s = tracer_xdmf_text("r.h5", &tr);
        assert_eq!(s.matches("TopologyType=\"Polyvertex\" NumberOfElements=\"5\"").count(), 3);
        assert_eq!(s.matches("GeometryType=\"X_Y_Z\"").count(), 3);
        // Sample 2 of a stream of 3 × 5 values: start 10, stride 1, count 5.
        assert!(s.contains(">10 1 5</DataItem>"), "{s}");
        assert!(s.contains("Dimensions=\"15\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">r.h5:/tracers/stream/pressure</DataItem>"));
        assert!(s.contains("<Time Value=\"2e-7\"/>"));
        assert!(s.contains("Function=\"0*$0\""));
        assert!(s.contains(">r.h5:/tracers/material</DataItem>") && s.contains(">r.h5:/tracers/plate</DataItem>"));
        assert!(s.contains("<Information Name=\"units\" Value=\"K\"/>"));
        tr.two_d = true;
        let s = tracer_xdmf_text("r.h5", &tr);
        assert!(s.contains(">2 0 1 1 1 5</DataItem>"), "{s}");
        assert!(s.contains("Dimensions=\"3 5\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">r.h5:/tracers/history/porosity</DataItem>"));
        assert!(!s.contains("/tracers/stream/"));
        // Every sample names each tracer by its id; the peaks once the run wrote them.
        assert_eq!(s.matches(">r.h5:/tracers/id</DataItem>").count(), 3);
        assert!(!s.contains("/tracers/peak/"), "no peaks before the run ends");
        tr.peaks = true;
        let s = tracer_xdmf_text("r.h5", &tr);
        for (name, q) in [("peak_pressure", "pressure"), ("peak_temperature", "temperature"), ("time_of_peak_pressure", "time_of_peak_pressure")] {
            assert_eq!(s.matches(&format!("<Attribute Name=\"{name}\" AttributeType=\"Scalar\" Center=\"Node\">")).count(), 3, "{name}");
            assert!(s.contains(&format!("Dimensions=\"5\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">r.h5:/tracers/peak/{q}</DataItem>")), "{s}");
        }
    }

    #[test]
    fn writes_file_atomically() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("run.xmf");
        write_xdmf(&p, "run.h5", &[0.0, 1.0], &[0.0, 1.0], &[(0, 0.0, fields())], &units()).unwrap();
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(t.contains("run.h5:/fields/000000/density"));
        assert!(!dir.path().join("run.xmf.tmp").exists());
        assert!(xdmf_text("x.h5", &[0.0], &[0.0, 1.0], &[], &units()).is_err());
    }
}
