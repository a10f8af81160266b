//! XDMF 3 light-data descriptor for a run file, so ParaView (or VisIt) opens the
//! HDF5 snapshots as one time series.
//!
//! The solver grid is 2D, but VTK's structured readers want a 3D grid, so the
//! mesh is described as a one-cell-thick 3D mesh: node dimensions
//! `2 (ny+1) (nx+1)` in XDMF's slowest-first (z, y, x) order, with the cell
//! thickness `dz` set equal to `dx`. Cell-centred fields `(ny, nx)` are then
//! read as `1 ny nx` arrays (the Xdmf3 reader accepts a rank mismatch when the
//! element counts agree). Node-centred fields would need `2 (ny+1) (nx+1)`
//! values on that mesh and are therefore not listed; the solver writes
//! cell-averaged velocities (`vx_cell`, `vy_cell`) for visualisation instead.
//!
//! A uniformly spaced grid is written as a `3DCoRectMesh` (origin + spacing); a
//! non-uniform one falls back to a `3DRectMesh` whose x and y node coordinates
//! are read from `/grid/x_nodes` and `/grid/y_nodes` in the HDF5 file.
//!
//! The HDF5 file is referenced by its base name only, so the `.h5`/`.xmf`
//! pair can be moved together.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use super::hdf5::Centring;

/// One snapshot as listed in the XDMF file: `(index, model time in s,
/// [(field name, centring)])`; `index` names the HDF5 group `/fields/NNNNNN`.
pub type SnapshotEntry = (usize, f64, Vec<(String, Centring)>);

/// Relative tolerance on node spacing below which a grid counts as uniform.
const UNIFORM_RTOL: f64 = 1e-9;

/// Writes `xmf_path`, an XDMF 3 temporal collection over `snapshots`.
///
/// * `h5_file_name` — the HDF5 file as it should be referenced from the `.xmf`,
///   normally its base name (e.g. `run.h5`), resolved by readers relative to
///   the `.xmf` file's directory.
/// * `x_nodes`, `y_nodes` — node coordinates in m (lengths `nx+1`, `ny+1`).
/// * `snapshots` — `(index, time in s, fields)` per snapshot, where `index`
///   names the HDF5 group `/fields/NNNNNN`; only [`Centring::Cell`] fields
///   are listed (see the module docs).
///
/// The text is written to a temporary file beside `xmf_path` and renamed over
/// it, so a reader never sees a half-written descriptor.
pub fn write_xdmf(xmf_path: &Path, h5_file_name: &str, x_nodes: &[f64], y_nodes: &[f64], snapshots: &[SnapshotEntry]) -> std::io::Result<()> {
    let text = xdmf_text(h5_file_name, x_nodes, y_nodes, snapshots)?;
    let mut tmp_name = xmf_path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, format!("XDMF path {} has no file name", xmf_path.display())))?
        .to_os_string();
    tmp_name.push(".tmp");
    let tmp_path = xmf_path.with_file_name(tmp_name);
    {
        let mut f = std::fs::File::create(&tmp_path)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp_path, xmf_path)
}

/// Builds the XDMF document text (see [`write_xdmf`]); exposed for tests and
/// for callers that want the text without touching the file system.
pub fn xdmf_text(h5_file_name: &str, x_nodes: &[f64], y_nodes: &[f64], snapshots: &[SnapshotEntry]) -> std::io::Result<String> {
    if x_nodes.len() < 2 || y_nodes.len() < 2 {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("XDMF for {h5_file_name}: grid needs at least 2 nodes per axis (got {} x {})", x_nodes.len(), y_nodes.len()),
        ));
    }
    let nx = x_nodes.len() - 1;
    let ny = y_nodes.len() - 1;
    let dx = (x_nodes[nx] - x_nodes[0]) / nx as f64;
    let dy = (y_nodes[ny] - y_nodes[0]) / ny as f64;
    let uniform = is_uniform(x_nodes) && is_uniform(y_nodes);
    let h5 = xml_escape(h5_file_name);

    // `write!` into a String cannot fail; the results are ignored with `let _`.
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    s.push_str("<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
    s.push_str("<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n");
    s.push_str("  <Domain>\n");
    s.push_str("    <Grid Name=\"mesoshock\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (index, time, fields) in snapshots {
        let _ = writeln!(s, "      <Grid Name=\"{index:06}\" GridType=\"Uniform\">");
        let _ = writeln!(s, "        <Time Value=\"{}\"/>", num(*time));
        if uniform {
            let _ = writeln!(s, "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"2 {} {}\"/>", ny + 1, nx + 1);
            s.push_str("        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n");
            let _ = writeln!(
                s,
                "          <DataItem Name=\"Origin\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{} {} {}</DataItem>",
                num(0.0),
                num(y_nodes[0]),
                num(x_nodes[0])
            );
            let _ = writeln!(
                s,
                "          <DataItem Name=\"Spacing\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{} {} {}</DataItem>",
                num(dx),
                num(dy),
                num(dx)
            );
            s.push_str("        </Geometry>\n");
        } else {
            let dz = (x_nodes[nx] - x_nodes[0]) / nx as f64;
            let _ = writeln!(s, "        <Topology TopologyType=\"3DRectMesh\" Dimensions=\"2 {} {}\"/>", ny + 1, nx + 1);
            s.push_str("        <Geometry GeometryType=\"VXVYVZ\">\n");
            let _ = writeln!(
                s,
                "          <DataItem Name=\"X\" Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{h5}:/grid/x_nodes</DataItem>",
                nx + 1
            );
            let _ = writeln!(
                s,
                "          <DataItem Name=\"Y\" Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{h5}:/grid/y_nodes</DataItem>",
                ny + 1
            );
            let _ = writeln!(
                s,
                "          <DataItem Name=\"Z\" Dimensions=\"2\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{} {}</DataItem>",
                num(0.0),
                num(dz)
            );
            s.push_str("        </Geometry>\n");
        }
        for (name, centring) in fields {
            if *centring != Centring::Cell {
                continue;
            }
            let name = xml_escape(name);
            let _ = writeln!(s, "        <Attribute Name=\"{name}\" AttributeType=\"Scalar\" Center=\"Cell\">");
            let _ = writeln!(
                s,
                "          <DataItem Dimensions=\"1 {ny} {nx}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{h5}:/fields/{index:06}/{name}</DataItem>"
            );
            s.push_str("        </Attribute>\n");
        }
        s.push_str("      </Grid>\n");
    }
    s.push_str("    </Grid>\n");
    s.push_str("  </Domain>\n");
    s.push_str("</Xdmf>\n");
    Ok(s)
}

/// True when consecutive node spacings agree to [`UNIFORM_RTOL`].
fn is_uniform(nodes: &[f64]) -> bool {
    let n = nodes.len() - 1;
    let mean = (nodes[n] - nodes[0]) / n as f64;
    let tol = UNIFORM_RTOL * mean.abs();
    nodes.windows(2).all(|w| ((w[1] - w[0]) - mean).abs() <= tol)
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
        vec![("density".to_string(), Centring::Cell), ("pressure".to_string(), Centring::Cell), ("vx".to_string(), Centring::Node)]
    }

    #[test]
    fn uniform_grid_is_corect_mesh_with_cell_fields() {
        // nx = 3, ny = 2, dx = 0.5 m, dy = 0.25 m, origin (x0, y0) = (1, -1) m.
        let x = [1.0, 1.5, 2.0, 2.5];
        let y = [-1.0, -0.75, -0.5];
        let snaps = vec![(0, 0.0, fields()), (7, 2.5e-6, fields())];
        let t = xdmf_text("run.h5", &x, &y, &snaps).unwrap();
        assert!(t.contains("<Xdmf Version=\"3.0\""));
        assert!(t.contains("CollectionType=\"Temporal\""));
        assert_eq!(t.matches("TopologyType=\"3DCoRectMesh\" Dimensions=\"2 3 4\"").count(), 2);
        assert!(t.contains("GeometryType=\"ORIGIN_DXDYDZ\""));
        assert!(t.contains(">0e0 -1e0 1e0</DataItem>"), "{t}");
        // DxDyDz in z, y, x order, with dz = dx.
        assert!(t.contains(">5e-1 2.5e-1 5e-1</DataItem>"), "{t}");
        assert!(t.contains("<Time Value=\"0e0\"/>"));
        assert!(t.contains("<Time Value=\"2.5e-6\"/>"));
        assert!(t.contains("Dimensions=\"1 2 3\""));
        assert!(t.contains(">run.h5:/fields/000000/density</DataItem>"));
        assert!(t.contains(">run.h5:/fields/000007/pressure</DataItem>"));
        assert_eq!(t.matches("Center=\"Cell\"").count(), 4);
        // Node fields cannot live on the one-cell-thick mesh and are left out.
        assert!(!t.contains("/vx<"));
        assert!(!t.contains("Center=\"Node\""));
    }

    #[test]
    fn non_uniform_grid_falls_back_to_rect_mesh() {
        let x = [0.0, 1.0, 3.0];
        let y = [0.0, 1.0];
        let t = xdmf_text("a&b.h5", &x, &y, &[(0, 0.0, fields())]).unwrap();
        assert!(t.contains("TopologyType=\"3DRectMesh\" Dimensions=\"2 2 3\""));
        assert!(t.contains("GeometryType=\"VXVYVZ\""));
        assert!(t.contains(">a&amp;b.h5:/grid/x_nodes</DataItem>"));
        assert!(t.contains(">a&amp;b.h5:/fields/000000/density</DataItem>"));
    }

    #[test]
    fn writes_file_atomically() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("run.xmf");
        write_xdmf(&p, "run.h5", &[0.0, 1.0], &[0.0, 1.0], &[(0, 0.0, fields())]).unwrap();
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(t.contains("run.h5:/fields/000000/density"));
        assert!(!dir.path().join("run.xmf.tmp").exists());
        assert!(xdmf_text("x.h5", &[0.0], &[0.0, 1.0], &[]).is_err());
    }
}
