//! The chart library: PNG files of the requested size whose marks land at the
//! pixels the axis mapping predicts, on linear and logarithmic axes.

use mesoshock::plot::{Chart, Image, Series, save_tiled_png, tile};
use std::path::Path;

#[path = "support/common.rs"]
mod common;

const RED: [u8; 3] = [200, 0, 0];
const BLUE: [u8; 3] = [0, 0, 200];
const GREEN: [u8; 3] = [0, 160, 0];

/// Width, height and RGB bytes of a PNG file.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(rgb: &[u8], width: u32, x: f64, y: f64) -> [u8; 3] {
    let k = 3 * (y.floor() as usize * width as usize + x.floor() as usize);
    [rgb[k], rgb[k + 1], rgb[k + 2]]
}

/// Whether `c` appears within `r` pixels of (x, y).
fn near(img: &Image, x: f64, y: f64, r: i64, c: [u8; 3]) -> bool {
    let (x, y) = (x.floor() as i64, y.floor() as i64);
    (-r..=r).any(|dy| (-r..=r).any(|dx| img.get((x + dx) as usize, (y + dy) as usize) == c))
}

fn linear_chart() -> Chart {
    Chart::new(500, 400)
        .title("Test chart")
        .x_label("x (m)")
        .y_label("y (Pa)")
        .x_range(0.0, 10.0)
        .y_range(0.0, 100.0)
        .add(Series::rect(2.0, 4.0, 20.0, 60.0).colour(RED).alpha(1.0).label("region"))
        .add(Series::line(&[1.0, 9.0], &[80.0, 80.0]).colour(BLUE).width(1).label("line"))
}

#[test]
fn png_has_the_requested_size_and_the_rectangle_where_the_axes_put_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.png");
    let chart = linear_chart();
    chart.save_png(&path).unwrap();
    let (w, h, rgb) = decode(&path);
    assert_eq!((w, h), (500, 400));
    let f = chart.frame().unwrap();
    // Inside the rectangle, well away from its edges.
    for (x, y) in [(2.2, 22.0), (3.0, 40.0), (3.8, 58.0)] {
        let (px, py) = f.to_pixel(x, y);
        assert_eq!(pixel(&rgb, w, px, py), RED, "inside at data ({x}, {y}) → pixel ({px}, {py})");
    }
    // Just outside each edge (two pixels beyond it).
    let (l, t) = f.to_pixel(2.0, 60.0);
    let (r, b) = f.to_pixel(4.0, 20.0);
    let mid = ((l + r) / 2.0, (t + b) / 2.0);
    for (px, py) in [(l - 2.0, mid.1), (r + 2.0, mid.1), (mid.0, t - 2.0), (mid.0, b + 2.0)] {
        assert_ne!(pixel(&rgb, w, px, py), RED, "outside at pixel ({px}, {py})");
    }
    // Pixels per data unit follow from the plot area: 2 m of x across 1/5 of its width.
    assert!(((r - l) - f.width / 5.0).abs() < 1e-9);
}

#[test]
fn a_line_is_drawn_at_its_data_position() {
    let chart = linear_chart();
    let img = chart.render().unwrap();
    let f = chart.frame().unwrap();
    for x in [1.5, 5.0, 8.5] {
        let (px, py) = f.to_pixel(x, 80.0);
        assert!(near(&img, px, py, 1, BLUE), "line missing at x = {x}");
        assert!(!near(&img, px, py + 6.0, 2, BLUE), "line too thick or misplaced at x = {x}");
    }
    // Nothing beyond the line's end.
    let (px, py) = f.to_pixel(9.5, 80.0);
    assert!(!near(&img, px, py, 2, BLUE));
}

#[test]
fn log_axes_map_decades_evenly() {
    let chart = Chart::new(420, 320).x_log().y_log().x_range(1.0, 1e4).y_range(1e-2, 1e2).add(Series::scatter(&[100.0], &[1.0]).colour(GREEN).radius(3.0));
    let f = chart.frame().unwrap();
    let (px, py) = f.to_pixel(100.0, 1.0);
    assert!((px - (f.left + f.width / 2.0)).abs() < 1e-9);
    assert!((py - (f.top + f.height / 2.0)).abs() < 1e-9);
    let img = chart.render().unwrap();
    assert_eq!(img.get(px as usize, py as usize), GREEN);
    assert_ne!(img.get((px + 8.0) as usize, py as usize), GREEN);
}

#[test]
fn histogram_bars_rise_from_zero_to_their_counts() {
    let chart = Chart::new(400, 300).add(Series::histogram(&[0.0, 1.0, 2.0, 3.0], &[2.0, 5.0, 1.0]).colour(BLUE).alpha(1.0));
    let f = chart.frame().unwrap();
    // The automatic range covers the bins and reaches down to zero.
    assert!(f.x_range.0 < 0.0 && f.x_range.1 > 3.0 && f.y_range.0 < 0.0 && f.y_range.1 > 5.0);
    let img = chart.render().unwrap();
    let (px, top) = f.to_pixel(1.5, 5.0);
    assert_eq!(img.get(px as usize, (top + 2.0) as usize), BLUE);
    assert_eq!(img.get(px as usize, (f.py(0.0) - 2.0) as usize), BLUE);
    assert_ne!(img.get(px as usize, (top - 3.0) as usize), BLUE);
    // The third bar is one count high: its top is a fifth of the second's height.
    let (qx, qtop) = f.to_pixel(2.5, 1.0);
    assert_eq!(img.get(qx as usize, (qtop + 2.0) as usize), BLUE);
    assert_ne!(img.get(qx as usize, (qtop - 3.0) as usize), BLUE);
}

#[test]
fn bands_and_error_bars_cover_their_spans() {
    let chart = Chart::new(400, 300)
        .x_range(0.0, 4.0)
        .y_range(0.0, 10.0)
        .add(Series::band(&[0.0, 4.0], &[2.0, 2.0], &[4.0, 8.0]).colour(RED).alpha(1.0))
        .add(Series::error_bars(&[3.0], &[1.0], &[0.5]).colour(BLUE));
    let f = chart.frame().unwrap();
    let img = chart.render().unwrap();
    // At x = 2 the band spans 2..6.
    let px = f.px(2.0);
    assert_eq!(img.get(px as usize, f.py(5.5) as usize), RED);
    assert_ne!(img.get(px as usize, f.py(6.5) as usize), RED);
    assert_ne!(img.get(px as usize, f.py(1.5) as usize), RED);
    // The error bar spans 0.5..1.5 at x = 3.
    assert!(near(&img, f.px(3.0), f.py(1.2), 1, BLUE));
    assert!(!near(&img, f.px(3.0), f.py(1.9), 1, BLUE));
}

#[test]
fn text_is_drawn_in_the_margins() {
    // Anti-aliased text: count dark pixels.
    let dark = |img: &Image, xs: std::ops::Range<usize>, ys: std::ops::Range<usize>| {
        ys.flat_map(|y| xs.clone().map(move |x| (x, y))).filter(|&(x, y)| img.get(x, y).iter().all(|&c| c < 100)).count()
    };
    let chart = linear_chart();
    let with = chart.render().unwrap();
    let texts = chart.texts().unwrap();
    let title = texts.iter().find(|(t, _)| t == "Test chart").expect("title listed").1;
    let rows = title.y0 as usize..title.y1.ceil() as usize;
    assert!(dark(&with, title.x0 as usize..title.x1.ceil() as usize, rows) > 60, "title pixels");
    let without = linear_chart().title("").render().unwrap();
    assert_eq!(dark(&without, 0..without.width, 0..6), 0);
    // Tick numbers below the x axis, each in its box.
    for (t, b) in texts.iter().filter(|(t, _)| ["0", "2", "4", "6", "8", "10"].contains(&t.as_str())) {
        assert!(dark(&with, b.x0 as usize..b.x1.ceil() as usize, b.y0 as usize..b.y1.ceil() as usize) > 3, "tick number {t} at {b:?}");
    }
    let f = chart.frame().unwrap();
    let below = (f.top + f.height) as usize + 8;
    assert!(dark(&with, 0..with.width, below..below + 14) > 30);
}

/// Every text of a chart inside the picture and apart from every other, for
/// crowded charts: long labels and titles, many legend entries, text series at
/// the same point and at the edge, large and tiny numbers.
#[test]
fn labels_never_overlap_or_leave_the_picture() {
    let long = "a very long axis label that would not fit in the room it has beside the plot area of a small chart";
    let charts = [
        linear_chart(),
        Chart::new(300, 220)
            .title("A title much too long for a chart three hundred pixels wide, on purpose")
            .note("and a note that is also rather long for this width")
            .x_label(long)
            .y_label(long)
            .add(Series::line(&[1.234567e-7, 9.87654e-6], &[-3.2e10, 4.4e10]).label("first series with a long name")),
        Chart::new(640, 420)
            .title("Log axes")
            .x_log()
            .y_log()
            .x_label("wall time (s)")
            .y_label("|relative difference|")
            .add(Series::scatter(&[3.0, 30.0, 300.0], &[0.3, 0.03, 0.003]).label("a"))
            .add(Series::text(300.0, 0.003, "10 cppr"))
            .add(Series::text(300.0, 0.003, "20 cppr"))
            .add(Series::text(300.0, 0.003, "40 cppr"))
            .add(Series::line(&[1.0, 1e3], &[1.0, 1e-3]).label("b"))
            .add(Series::line(&[1.0, 1e3], &[1e-3, 1.0]).label("c")),
        Chart::new(520, 400)
            .title("Peak pressure")
            .note("17 of 3400 tracers outside the 0.5–99.5 percentiles left out")
            .x_label("peak pressure (GPa)")
            .y_label("share of component volume")
            .add(Series::histogram(&[0.0, 10.5, 21.0, 31.5], &[0.1, 0.5, 0.2]).label("matrix"))
            .add(Series::histogram(&[0.0, 10.5, 21.0, 31.5], &[0.3, 0.4, 0.1]).label("chondrules")),
    ];
    for (n, chart) in charts.iter().enumerate() {
        if let Some(d) = std::env::var_os("MESOSHOCK_PLOT_DUMP") {
            chart.save_png(&Path::new(&d).join(format!("crowded_{n}.png"))).unwrap();
        }
        let texts = chart.texts().unwrap();
        let (w, h) = (chart.render().unwrap().width as f64, chart.render().unwrap().height as f64);
        for (i, (t, b)) in texts.iter().enumerate() {
            assert!(b.inside(w, h), "chart {n}: `{t}` at {b:?} leaves the {w} × {h} picture");
            for (u, c) in &texts[i + 1..] {
                assert!(!b.overlaps(c), "chart {n}: `{t}` at {b:?} overlaps `{u}` at {c:?}");
            }
        }
        // Tick numbers on the y axis stay clear of the plot area.
        let f = chart.frame().unwrap();
        assert!(texts.iter().filter(|(_, b)| b.y0 > f.top + f.height).all(|(_, b)| b.y0 >= f.top + f.height + 1.0));
    }
}

#[test]
fn charts_tile_side_by_side() {
    let c = |n: f64| Chart::new(300, 200).add(Series::histogram(&[0.0, 1.0], &[n]));
    let img = tile(&[c(1.0), c(2.0), c(3.0)], 3).unwrap();
    assert_eq!((img.width, img.height), (900, 200));
    let img = tile(&[c(1.0), c(2.0), c(3.0)], 2).unwrap();
    assert_eq!((img.width, img.height), (600, 400));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.png");
    save_tiled_png(&path, &[c(1.0), c(2.0)], 2).unwrap();
    assert_eq!(decode(&path).0, 600);
}

#[test]
fn bad_ranges_and_sizes_are_errors() {
    let e = Chart::new(50, 40).render().unwrap_err();
    assert!(e.contains("too small"), "{e}");
    let e = Chart::new(400, 300).x_range(1.0, 1.0).render().unwrap_err();
    assert!(e.contains("x range"), "{e}");
    let e = Chart::new(400, 300).y_log().y_range(0.0, 1.0).render().unwrap_err();
    assert!(e.contains("log axis"), "{e}");
    let e = linear_chart().save_png(Path::new("/nonexistent-dir/c.png")).unwrap_err();
    assert!(e.contains("cannot write"), "{e}");
}

fn mesoshock(args: &[&str]) -> (i32, String) {
    let (code, _, err) = common::mesoshock(args);
    (code, err)
}

#[test]
fn meteorite_plot_puts_runs_and_groups_where_the_axes_say() {
    use mesoshock::analysis::results_table::ResultsTable;
    use mesoshock::plot::{PALETTE, meteorites};
    let csv = "matrix_material,v_i,A_mf,phi_bf,phi_bf_sd\ndunite,1000,0.5,0.2,0.01\ndunite,1500,0.45,0.1,\nserpentine,1000,0.12,0.3,0.02\n";
    let table = ResultsTable::from_csv(csv, "r.csv").unwrap();
    let pts = meteorites::points(&table).unwrap();
    assert_eq!(pts.len(), 3);
    assert_eq!((pts[0].matrix, pts[0].porosity, pts[0].porosity_sd), (50.0, 20.0, Some(1.0)));
    assert_eq!(pts[1].porosity_sd, None);
    let chart = meteorites::chart(&pts);
    let f = chart.frame().unwrap();
    let img = chart.render().unwrap();
    // Velocities sorted: 1000 m/s takes the first palette colour, 1500 the second.
    let (x, y) = f.to_pixel(50.0, 20.0);
    assert_eq!(img.get(x as usize, y as usize), PALETTE[0]);
    let (x, y) = f.to_pixel(45.0, 10.0);
    assert_eq!(img.get(x as usize, y as usize), PALETTE[1]);
    // Inside the carbonaceous range, away from points and labels: the shade, not white.
    let (x, y) = f.to_pixel(62.0, 6.0);
    let shade = img.get(x as usize, y as usize);
    assert!(shade != [255, 255, 255] && shade[2] > shade[0], "{shade:?}");
    // Outside both ranges (and away from the legend): background or grid only.
    let (x, y) = f.to_pixel(88.0, 17.5);
    assert!(img.get(x as usize, y as usize)[0] >= 230);

    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("r.csv");
    std::fs::write(&input, csv).unwrap();
    let out = dir.path().join("m.png");
    let (code, err) = mesoshock(&["plot", "meteorites", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (w, h, _) = decode(&out);
    assert_eq!((w, h), (720, 540));
    let (code, err) = mesoshock(&["plot", "meteorites", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("exists"), "{err}");

    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "v_i,A_mf,phi_bf\n1000,0.5,0.2\n1000,0.5,porous\n").unwrap();
    let (code, err) = mesoshock(&["plot", "meteorites", bad.to_str().unwrap(), "-o", dir.path().join("b.png").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.csv") && err.contains("line 3") && err.contains("phi_bf") && err.contains("porous"), "{err}");
    std::fs::write(&bad, "v_i,A_mf\n1000,0.5\n").unwrap();
    let (code, err) = mesoshock(&["plot", "meteorites", bad.to_str().unwrap(), "-o", dir.path().join("b.png").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("missing column") && err.contains("phi_bf"), "{err}");
    std::fs::write(&bad, "v_i,A_mf,phi_bf\n1000,50,0.2\n").unwrap();
    let (code, err) = mesoshock(&["plot", "meteorites", bad.to_str().unwrap(), "-o", dir.path().join("b.png").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("line 2") && err.contains("A_mf") && err.contains("fraction"), "{err}");
}

#[test]
fn meteorite_plot_of_a_sweep_with_seeds_draws_the_seed_means_with_their_spread() {
    use mesoshock::analysis::results_table::{ResultsTable, RowKind, Rows};
    use mesoshock::plot::meteorites;
    let csv = "row,point,seed,v_i,A_mf,phi_bf\n\
               run,0,1,1000,0.50,0.30\n\
               run,0,2,1000,0.52,0.34\n\
               run,1,1,2000,0.40,0.20\n\
               run,1,2,2000,0.42,0.22\n\
               seed_mean,0,2 seeds,1000,0.51,0.32\n\
               seed_sd,0,2 seeds,0,0.014,0.028\n\
               seed_mean,1,1 seeds,2000,0.41,0.21\n\
               seed_sd,1,1 seeds,0,,\n";
    let table = ResultsTable::from_csv(csv, "results.csv").unwrap();
    let (pts, sel) = meteorites::select_points(&table, None).unwrap();
    assert_eq!(sel.kind, RowKind::SeedMean);
    assert_eq!(pts.len(), 2);
    assert_eq!((pts[0].v_i, pts[0].matrix, pts[0].porosity), (Some(1000.0), 51.0, 32.0));
    assert!(pts[0].porosity_sd.is_some_and(|s| (s - 2.8).abs() < 1e-12), "{:?}", pts[0]);
    // a point whose σ is empty (one seed) has no error bar, not a zero one
    assert_eq!((pts[1].v_i, pts[1].porosity_sd), (Some(2000.0), None));
    assert!(sel.note.contains("using the 2 seed_mean rows; left out 4 run and 2 seed_sd rows") && sel.note.contains("(1 of 2)"), "{}", sel.note);
    // every run on request, none of them at v_i = 0
    let (runs, sel) = meteorites::select_points(&table, Some(Rows::Runs)).unwrap();
    assert_eq!((runs.len(), sel.kind), (4, RowKind::Run));
    assert!(runs.iter().all(|p| p.v_i.is_some_and(|v| v > 0.0) && p.porosity_sd.is_none()));
    // a negative spread is an error that names the σ row
    let bad = csv.replace("seed_sd,0,2 seeds,0,0.014,0.028", "seed_sd,0,2 seeds,0,0.014,-0.028");
    let e = meteorites::select_points(&ResultsTable::from_csv(&bad, "results.csv").unwrap(), None).unwrap_err();
    assert!(e.contains("results.csv: line 7: column phi_bf") && e.contains("-0.028"), "{e}");
}
