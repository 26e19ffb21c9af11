//! The timing figures of docs/io.md, from `sdu run --stats` JSON and `cyclictest
//! --histfile`: OUT.svg, for each rate the fraction of wake-ups later than x, `sdu run`
//! beside `cyclictest` run alongside on the same machine; and OUT-roundtrip.svg, the
//! fraction of image reads and writes (one Modbus round trip each) longer than x.
//! `scripts/latency.sh` measures and calls this.
//!
//!   cargo run --release -p sdu-runtime --example latency_figure -- OUT.svg \
//!       RATE_HZ SDU_STATS.json CYCLICTEST.hist [RATE_HZ SDU_STATS.json CYCLICTEST.hist ...]

use sdu_plot::{Chart, LineStyle, Series, render_svg_stack};

/// (lower edge µs, count) bins → (x µs, log10 of the fraction later than x).
fn exceedance(bins: &[(f64, f64)], bin_us: f64) -> (Vec<f64>, Vec<f64>) {
    let total: f64 = bins.iter().map(|b| b.1).sum();
    let mut left = total;
    let (mut x, mut y) = (vec![0.0], vec![0.0]);
    for (edge, c) in bins {
        left -= c;
        x.push(edge + bin_us);
        // One wake-up in the total is the floor: below it the curve ends.
        y.push((left.max(0.5) / total).log10());
    }
    (x, y)
}

fn sdu_bins(path: &str, which: &str) -> Result<(Vec<(f64, f64)>, f64), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let w = &v[which];
    let bin = w["bin_us"].as_f64().ok_or(format!("{path}: no bin_us"))?;
    let bins = w["bins"]
        .as_array()
        .ok_or(format!("{path}: no bins"))?
        .iter()
        .filter_map(|b| Some((b[0].as_f64()?, b[1].as_f64()?)))
        .collect();
    Ok((bins, bin))
}

fn cyclictest_bins(path: &str) -> Result<Vec<(f64, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    Ok(text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            let us: f64 = it.next()?.parse().ok()?;
            let n: f64 = it.next()?.parse().ok()?;
            (n > 0.0).then_some((us, n))
        })
        .collect())
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((out, rest)) = args.split_first() else {
        return Err("usage: latency_figure OUT.svg (RATE_HZ SDU.json CYCLIC.hist)...".into());
    };
    let mut charts = Vec::new();
    let mut trips = Vec::new();
    for triple in rest.chunks(3) {
        let [rate, sdu, cyc] = triple else {
            return Err("arguments come in threes: RATE_HZ SDU.json CYCLIC.hist".into());
        };
        let (read, rb) = sdu_bins(sdu, "read")?;
        let (write, wb) = sdu_bins(sdu, "write")?;
        let (xr, yr) = exceedance(&read, rb);
        let (xw, yw) = exceedance(&write, wb);
        let x_max = xr.iter().chain(&xw).copied().fold(0.0, f64::max);
        trips.push(
            Chart::new(
                format!("Modbus round trip on loopback, {rate} Hz loop, 60 s"),
                "duration [µs]",
                "log10(fraction longer)",
            )
            .with_series(Series::new("read the input image (function 3)", xr, yr))
            .with_series(
                Series::new("write the output image (function 16)", xw, yw)
                    .with_style(LineStyle::Dashed),
            )
            .x_range(0.0, x_max.max(1.0)),
        );
        let (bins, bin_us) = sdu_bins(sdu, "wake_latency")?;
        let (xs, ys) = exceedance(&bins, bin_us);
        let (xc, yc) = exceedance(&cyclictest_bins(cyc)?, 1.0);
        let x_max = xs.iter().chain(&xc).copied().fold(0.0, f64::max);
        charts.push(
            Chart::new(
                format!("wake-up latency at {rate} Hz, 60 s"),
                "latency [µs]",
                "log10(fraction of wake-ups later)",
            )
            .with_series(Series::new("sdu run (Modbus to the HIL)", xs, ys))
            .with_series(
                Series::new("cyclictest, same interval, alongside", xc, yc)
                    .with_style(LineStyle::Dashed),
            )
            .x_range(0.0, x_max.max(1.0)),
        );
    }
    let svg = render_svg_stack(&charts).map_err(|e| e.to_string())?;
    std::fs::write(out, svg).map_err(|e| format!("{out}: {e}"))?;
    let trip_path = out.strip_suffix(".svg").unwrap_or(out).to_string() + "-roundtrip.svg";
    let svg = render_svg_stack(&trips).map_err(|e| e.to_string())?;
    std::fs::write(&trip_path, svg).map_err(|e| format!("{trip_path}: {e}"))?;
    println!("wrote {out} and {trip_path}");
    Ok(())
}
