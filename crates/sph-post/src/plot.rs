//! `history.png`: energies and momentum against time, drawn with plotters' bitmap backend and the DejaVu Sans
//! font embedded in the crate (`assets/`, Bitstream Vera licence), so nothing is needed from the system.
//! Written to a temporary name and renamed when complete.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;

use crate::atomic::temp_name;
use crate::error::{PostError, Result};
use crate::history::History;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

fn register_font() -> std::result::Result<(), String> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font could not be loaded".to_string())
    })
    .clone()
}

/// A named curve of the history: label, colour, value.
type Curve = (&'static str, RGBColor, fn(&sph_core::Diagnostics) -> f64);

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).abs().max(1e-12 * hi.abs().max(1e-300));
    (lo - pad, hi + pad)
}

/// One panel: the `curves` of the history against time, with a legend.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    rows: &[sph_core::Diagnostics],
    curves: &[Curve],
) -> std::result::Result<(), String> {
    let t_range = range(rows.iter().map(|d| d.time));
    let y_range = range(
        rows.iter()
            .flat_map(|d| curves.iter().map(move |(_, _, f)| f(d))),
    );
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .caption(caption, ("sans-serif", 18))
        .build_cartesian_2d(t_range.0..t_range.1, y_range.0..y_range.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("time")
        .y_label_formatter(&|v| format!("{v:.3e}"))
        .draw()
        .map_err(|e| e.to_string())?;
    for &(name, color, f) in curves {
        chart
            .draw_series(LineSeries::new(
                rows.iter().map(|d| (d.time, f(d))),
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

const ENERGY: [Curve; 4] = [
    ("kinetic", RED, |d| d.kinetic),
    ("internal", BLUE, |d| d.internal),
    ("potential", GREEN, |d| d.potential),
    ("total", BLACK, |d| d.total),
];

const MOMENTUM: [Curve; 3] = [
    ("x", RED, |d| d.momentum[0]),
    ("y", BLUE, |d| d.momentum[1]),
    ("z", GREEN, |d| d.momentum[2]),
];

/// Draws the history to `path` (PNG, 1200 × 800): energies on top, momentum below.
pub fn write_history_png(path: &Path, history: &History, title: &str) -> Result<()> {
    let fail = |m: String| PostError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    register_font().map_err(fail)?;
    let tmp = temp_name(path).with_extension("tmp.png");
    let draw = || -> std::result::Result<(), String> {
        let root = BitMapBackend::new(&tmp, (1200, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 24))
            .map_err(|e| e.to_string())?;
        let (top, bottom) = root.split_vertically(380);
        panel(&top, "energy", &history.rows, &ENERGY)?;
        panel(&bottom, "momentum", &history.rows, &MOMENTUM)?;
        root.present().map_err(|e| e.to_string())
    };
    if let Err(m) = draw() {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(m));
    }
    std::fs::rename(&tmp, path).map_err(|e| PostError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_png_with_the_embedded_font() {
        let dir = std::env::temp_dir().join(format!("sph-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut h = History::default();
        for k in 0..200 {
            let t = k as f64 * 0.01;
            h.record(sph_core::Diagnostics {
                time: t,
                step: k,
                dt: 0.01,
                kinetic: t.sin().powi(2),
                internal: t.cos().powi(2),
                potential: 0.0,
                total: 1.0,
                momentum: [t, -t, 0.0],
                mass_moment: [0.0; 3],
                active: 10,
                rho_min: 1.0,
                rho_max: 1.0,
                p_min: 0.0,
                p_max: 0.0,
                v_max: 0.0,
            });
        }
        let path = dir.join("history.png");
        write_history_png(&path, &h, "test run").unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "temporary files left behind");
        // an empty history still draws
        write_history_png(&path, &History::default(), "empty").unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
