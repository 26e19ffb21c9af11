//! End-to-end tests of the public API.

use sdu_plot::{
    Chart, LineStyle, MAX_DRAW_POINTS, PlotError, Series, decimate_min_max, render_svg,
    render_svg_stack, write_svg,
};

fn time(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

fn sample_chart() -> Chart {
    let t = time(500, 0.01);
    let z: Vec<f64> = t
        .iter()
        .map(|t| (8.0 * t).sin() * (-0.5 * t).exp())
        .collect();
    let road: Vec<f64> = t
        .iter()
        .map(|t| if *t > 1.0 { 0.05 } else { 0.0 })
        .collect();
    let ref_line = vec![0.02; t.len()];
    Chart::new("Quarter car: body heave", "time [s]", "displacement [m]")
        .with_series(Series::new("z_body", t.clone(), z))
        .with_series(Series::new("z_road", t.clone(), road).with_style(LineStyle::Dashed))
        .with_series(Series::new("limit", t, ref_line).with_style(LineStyle::Dotted))
}

fn assert_svg_document(svg: &str) {
    assert!(
        svg.starts_with("<svg"),
        "starts with {:?}",
        &svg[..svg.len().min(40)]
    );
    assert!(
        svg.trim_end().ends_with("</svg>"),
        "ends with {:?}",
        &svg[svg.len().saturating_sub(40)..]
    );
    // Crude well-formedness: every element that is opened is closed.
    let opened = svg.matches("<text").count();
    let closed = svg.matches("</text>").count();
    assert_eq!(opened, closed);
}

/// The text content of all `<text>` elements, unescaped enough for tests.
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        rest = &rest[start..];
        let Some(gt) = rest.find('>') else { break };
        let Some(end) = rest.find("</text>") else {
            break;
        };
        out.push(
            rest[gt + 1..end]
                .trim()
                .replace("&amp;", "&")
                .replace("&lt;", "<"),
        );
        rest = &rest[end..];
    }
    out
}

#[test]
fn svg_contains_title_axis_labels_and_legend() {
    let svg = render_svg(&sample_chart()).expect("render");
    assert_svg_document(&svg);
    let texts = texts(&svg);
    for wanted in [
        "Quarter car: body heave",
        "time [s]",
        "displacement [m]",
        "z_body",
        "z_road",
        "limit",
    ] {
        assert!(
            texts.iter().any(|t| t == wanted),
            "missing text {wanted:?} in {texts:?}"
        );
    }
    // The embedded font's family is what the SVG asks for.
    assert!(svg.contains("font-family=\"sans-serif\""));
    // Dashed and dotted series use a dash array, not one element per dash.
    assert!(svg.contains("stroke-dasharray=\"10 6\""));
    assert!(svg.contains("stroke-dasharray=\"1 5\""));
    // Series lines + legend lines: 3 series, each one polyline, plus legend.
    assert!(svg.matches("<polyline").count() < 50);
}

#[test]
fn special_characters_are_escaped() {
    let chart = Chart::new("a < b & c", "x [m]", "F [N]").with_series(Series::new(
        "<tag>",
        vec![0.0, 1.0],
        vec![0.0, 1.0],
    ));
    let svg = render_svg(&chart).expect("render");
    assert!(svg.contains("a &lt; b &amp; c"));
    assert!(!svg.contains("<tag>"));
}

#[test]
fn series_with_nan_and_inf_renders() {
    let t = time(100, 0.1);
    let mut y: Vec<f64> = t.iter().map(|t| t * t).collect();
    y[10] = f64::NAN;
    y[50] = f64::INFINITY;
    y[51] = f64::NEG_INFINITY;
    let mut x = t.clone();
    x[70] = f64::NAN;
    let chart = Chart::new("with gaps", "time [s]", "y [-]").with_series(Series::new("y", x, y));
    let svg = render_svg(&chart).expect("NaN points are skipped, not an error");
    assert_svg_document(&svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}

#[test]
fn all_nan_series_renders_empty_axes() {
    let chart = Chart::new("nothing", "time [s]", "y [-]").with_series(Series::new(
        "y",
        vec![0.0, 1.0],
        vec![f64::NAN, f64::NAN],
    ));
    let svg = render_svg(&chart).expect("render");
    assert_svg_document(&svg);
    assert!(texts(&svg).iter().any(|t| t == "y"));
}

#[test]
fn flat_series_renders() {
    let chart = Chart::new("flat", "time [s]", "y [m]").with_series(Series::new(
        "c",
        time(10, 1.0),
        vec![3.0; 10],
    ));
    let svg = render_svg(&chart).expect("render");
    assert_svg_document(&svg);
    let chart = Chart::new("zero", "time [s]", "y [m]").with_series(Series::new(
        "c",
        time(10, 1.0),
        vec![0.0; 10],
    ));
    assert_svg_document(&render_svg(&chart).expect("render"));
}

#[test]
fn x_range_restricts_drawing() {
    let t = time(1000, 0.01);
    let y: Vec<f64> = t.iter().map(|t| t.powi(3)).collect();
    let chart = Chart::new("zoom", "time [s]", "y [m]")
        .with_series(Series::new("y", t, y))
        .x_range(2.0, 3.0);
    let svg = render_svg(&chart).expect("render");
    assert_svg_document(&svg);
    // Tick labels come from the zoomed range only (y in 8..27).
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "2.5"), "{texts:?}");
    assert!(
        !texts.iter().any(|t| t == "900" || t == "1000"),
        "{texts:?}"
    );
}

#[test]
fn mismatched_lengths_are_an_error() {
    let chart = Chart::new("bad", "x", "y").with_series(Series::new(
        "short y",
        vec![0.0, 1.0, 2.0],
        vec![0.0, 1.0],
    ));
    match render_svg(&chart) {
        Err(PlotError::LengthMismatch {
            label,
            x_len,
            y_len,
            ..
        }) => {
            assert_eq!(label, "short y");
            assert_eq!((x_len, y_len), (3, 2));
        }
        other => panic!("expected LengthMismatch, got {other:?}"),
    }
}

#[test]
fn empty_inputs_are_errors() {
    let chart = Chart::new("empty", "x", "y").with_series(Series::new("e", vec![], vec![]));
    assert!(matches!(
        render_svg(&chart),
        Err(PlotError::EmptySeries { .. })
    ));
    assert!(matches!(
        render_svg(&Chart::new("none", "x", "y")),
        Err(PlotError::NoSeries { .. })
    ));
    assert!(matches!(render_svg_stack(&[]), Err(PlotError::NoCharts)));
    let chart = sample_chart().x_range(1.0, 1.0);
    assert!(matches!(
        render_svg(&chart),
        Err(PlotError::InvalidXRange { .. })
    ));
    let chart = sample_chart().size(0, 100);
    assert!(matches!(
        render_svg(&chart),
        Err(PlotError::InvalidSize { .. })
    ));
}

#[test]
fn stack_contains_every_panel() {
    let t = time(300, 0.01);
    let panel = |name: &str, unit: &str, k: f64| {
        let y: Vec<f64> = t.iter().map(|t| k * (5.0 * t).sin()).collect();
        Chart::new(name, "time [s]", format!("{name} [{unit}]"))
            .with_series(Series::new(format!("{name} body"), t.clone(), y))
            .size(800, 250)
    };
    let charts = [
        panel("displacement", "m", 0.01),
        panel("velocity", "m/s", 0.05),
        panel("acceleration", "m/s^2", 0.25),
    ];
    let svg = render_svg_stack(&charts).expect("render");
    assert_svg_document(&svg);
    assert!(svg.contains("width=\"800\"") && svg.contains("height=\"750\""));
    let texts = texts(&svg);
    for c in &charts {
        assert!(texts.contains(&c.title));
        assert!(texts.contains(&c.y_label));
    }
    assert_eq!(texts.iter().filter(|t| *t == "time [s]").count(), 3);
    // A bad panel anywhere fails the whole stack.
    let mut bad = charts.to_vec();
    bad[1].series[0].y.pop();
    assert!(matches!(
        render_svg_stack(&bad),
        Err(PlotError::LengthMismatch { .. })
    ));
}

#[test]
fn decimation_keeps_global_extremes_of_100k_points() {
    let n = 100_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-4;
            // Chirp-like signal plus a deterministic "noise" term.
            let noise = ((i * 7919) % 1000) as f64 / 1000.0 - 0.5;
            (t, (t * t * 40.0).sin() + 0.2 * noise)
        })
        .collect();
    let (i_max, max) = pts
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p.1))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let (i_min, min) = pts
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p.1))
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });

    let d = decimate_min_max(&pts, MAX_DRAW_POINTS);
    assert!(d.len() <= MAX_DRAW_POINTS, "{} points", d.len());
    assert!(d.contains(&pts[i_max]), "global max {max} lost");
    assert!(d.contains(&pts[i_min]), "global min {min} lost");
    let d_max = d.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let d_min = d.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    assert_eq!((d_min, d_max), (min, max));
}

#[test]
fn large_series_svg_is_small() {
    let n = 100_000;
    let t = time(n, 1e-4);
    let y: Vec<f64> = (0..n).map(|i| ((i * 7919) % 1000) as f64).collect();
    let chart = Chart::new("noise", "time [s]", "y [-]")
        .with_series(Series::new("noise", t.clone(), y.clone()))
        .with_series(Series::new("noise dashed", t, y).with_style(LineStyle::Dashed));
    let svg = render_svg(&chart).expect("render");
    assert_svg_document(&svg);
    // 2 series × ≤ 4000 points × ≤ ~10 bytes each, plus axes.
    assert!(svg.len() < 150_000, "{} bytes", svg.len());
}

#[test]
fn write_svg_writes_file_and_names_path_on_error() {
    let dir = std::env::temp_dir().join(format!("sdu-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let ok_path = dir.join("chart.svg");
    write_svg(&ok_path, &sample_chart()).expect("write");
    let written = std::fs::read_to_string(&ok_path).expect("read back");
    assert_svg_document(&written);
    std::fs::remove_dir_all(&dir).ok();

    let bad_path = dir.join("does-not-exist").join("chart.svg");
    let err = write_svg(&bad_path, &sample_chart()).expect_err("directory is missing");
    assert!(matches!(err, PlotError::Io { ref path, .. } if path == &bad_path));
    let msg = err.to_string();
    assert!(msg.contains(&bad_path.display().to_string()), "{msg}");
}

#[test]
fn log_log_chart_labels_its_decades() {
    let f: Vec<f64> = (0..=40)
        .map(|k| 10f64.powf(-1.0 + 0.1 * f64::from(k)))
        .collect();
    let h: Vec<f64> = f.iter().map(|f| 1.0 / (1.0 + f * f)).collect();
    let svg = render_svg(
        &Chart::new("Bode", "frequency [Hz]", "|H|")
            .with_series(Series::new("H", f, h))
            .log_x()
            .log_y(),
    )
    .expect("render");
    assert_svg_document(&svg);
    let t = texts(&svg);
    // x: 0.1 … 1000 Hz; y: 1e-6 … 1 (labels print the values, not their logarithms).
    for label in ["0.1", "1", "10", "100", "1000", "1e-6"] {
        assert!(t.iter().any(|s| s == label), "{label} not in {t:?}");
    }
    assert!(
        !t.iter().any(|s| s == "-1"),
        "a logarithm printed as a label: {t:?}"
    );
}
