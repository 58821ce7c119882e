//! The run's curves as PNG: `history.png` (energies and momentum against time) and `rigid_walls.png` (each
//! wall's normal force and impulse), drawn with plotters' bitmap backend and the DejaVu Sans font embedded
//! in the crate (`assets/`, Bitstream Vera licence), so nothing is needed from the system. Each panel names
//! its quantity and unit, keeps its legend beside the curves, and leaves out curves that are zero
//! throughout (components zero by symmetry or dimension). Written to a temporary name and renamed when
//! complete.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::atomic::temp_name;
use crate::error::{PostError, Result};
use crate::history::History;
use crate::table::Table;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font with plotters (once).
pub(crate) fn register_font() -> std::result::Result<(), String> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font could not be loaded".to_string())
    })
    .clone()
}

/// The axis labels of the run's plots: each quantity with its unit when the case states `units`.
#[derive(Debug, Clone)]
pub struct Labels {
    /// The time axis, e.g. `time [ms]`.
    pub time: String,
    /// Energies.
    pub energy: String,
    /// Momentum and impulse.
    pub momentum: String,
    /// Forces.
    pub force: String,
}

impl Default for Labels {
    fn default() -> Self {
        Self {
            time: "time".into(),
            energy: "energy".into(),
            momentum: "momentum".into(),
            force: "force".into(),
        }
    }
}

/// One curve: its legend entry, colour and points.
pub struct Curve {
    /// The legend entry.
    pub label: String,
    /// Its colour.
    pub color: RGBColor,
    /// (x, y) points in order.
    pub points: Vec<(f64, f64)>,
}

/// One panel: its y axis's label and curves.
pub struct Panel {
    /// The quantity and unit of the y axis.
    pub y_label: String,
    /// The curves; those zero throughout are left out.
    pub curves: Vec<Curve>,
    /// The y axis' range (default: the curves' with a margin).
    pub y_range: Option<(f64, f64)>,
}

/// The colours of successive curves.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 80, 200),
    RGBColor(20, 140, 60),
    RGBColor(0, 0, 0),
    RGBColor(200, 120, 0),
    RGBColor(130, 40, 160),
];

/// The range of the finite `values`, with a margin of 5 % if `pad` (or where they are all one value).
fn range(values: impl Iterator<Item = f64>, pad: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if !pad && hi > lo {
        return (lo, hi);
    }
    let margin = 0.05 * (hi - lo).abs().max(1e-12 * hi.abs().max(1e-300));
    (lo - margin, hi + margin)
}

/// A tick label short enough to read on an axis spanning `span`: zero for what is round-off of the span,
/// plain decimals between 10⁻³ and 10⁵ (to three significant digits of the span), else a mantissa of up
/// to three decimals and an exponent.
pub fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    let trim = |s: String| s.trim_end_matches('0').trim_end_matches('.').to_string();
    if a <= 1e-9 * span.abs() || a == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&a) {
        // three significant digits of the span
        let decimals = (3 - span.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            trim(s)
        } else {
            s
        }
    } else {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa.to_string())),
            None => s,
        }
    }
}

/// The curves of `panel` that are not zero throughout: a curve whose largest size is below 10⁻¹² of the
/// panel's is zero by symmetry or dimension (and a panel of zeros shows none).
fn visible(panel: &Panel) -> Vec<&Curve> {
    let size = |c: &Curve| c.points.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let largest = panel.curves.iter().map(size).fold(0.0, f64::max);
    panel
        .curves
        .iter()
        .filter(|c| size(c) > 1e-12 * largest && largest > 0.0)
        .collect()
}

/// Draws one panel into `area`: the chart on the left, its legend in a column on the right.
pub(crate) fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x_label: &str,
    panel: &Panel,
) -> std::result::Result<(), String> {
    let curves = visible(panel);
    let (w, _) = area.dim_in_pixel();
    let (chart_area, legend) = area.split_horizontally(w.saturating_sub(200));
    // (time runs from its first value to its last, the values get a margin)
    let x = range(
        curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)),
        false,
    );
    let y = range(
        curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)),
        true,
    );
    let (x_span, y_span) = (x.1 - x.0, y.1 - y.0);
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(96)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_label_formatter(&|v| tick(*v, x_span))
        .y_label_formatter(&|v| tick(*v, y_span))
        .x_labels(8)
        .y_labels(7)
        .draw()
        .map_err(|e| e.to_string())?;
    for c in &curves {
        chart
            .draw_series(LineSeries::new(
                c.points.iter().copied(),
                c.color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?;
    }
    for (k, c) in curves.iter().enumerate() {
        let y = 30 + 26 * k as i32;
        legend
            .draw(&PathElement::new(
                vec![(8, y), (36, y)],
                c.color.stroke_width(3),
            ))
            .map_err(|e| e.to_string())?;
        legend
            .draw(&Text::new(
                c.label.clone(),
                (44, y - 9),
                ("sans-serif", 16).into_font().color(&BLACK),
            ))
            .map_err(|e| e.to_string())?;
    }
    if curves.is_empty() {
        legend
            .draw(&Text::new(
                "(zero throughout)",
                (8, 24),
                ("sans-serif", 15).into_font().color(&BLACK),
            ))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The title in a size that fits `width` pixels (shortened with an ellipsis if even the smallest does
/// not).
pub(crate) fn fitted_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    width: u32,
) -> (String, u32) {
    let fits = |text: &str, size: u32| {
        area.estimate_text_size(text, &("sans-serif", size).into_text_style(area))
            .map(|(w, _)| w + 40 <= width)
            .unwrap_or(true)
    };
    for size in [24, 21, 18, 16] {
        if fits(title, size) {
            return (title.to_string(), size);
        }
    }
    let mut chars: Vec<char> = title.chars().collect();
    while chars.len() > 1 {
        chars.pop();
        let text: String = chars.iter().collect::<String>() + "…";
        if fits(&text, 16) {
            return (text, 16);
        }
    }
    (title.to_string(), 16)
}

/// Draws `panels` one above the other under `title` into `path` (PNG, 1200 px wide).
pub fn write_panels_png(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<()> {
    let fail = |m: String| PostError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    register_font().map_err(fail)?;
    let tmp = temp_name(path).with_extension("tmp.png");
    let (width, height) = (1200u32, 60 + 380 * panels.len().max(1) as u32);
    let draw = || -> std::result::Result<(), String> {
        let root = BitMapBackend::new(&tmp, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (text, size) = fitted_title(&root, title, width);
        let root = root
            .titled(&text, ("sans-serif", size))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(panels) {
            draw_panel(area, x_label, panel)?;
        }
        root.present().map_err(|e| e.to_string())
    };
    if let Err(m) = draw() {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(m));
    }
    std::fs::rename(&tmp, path).map_err(|e| PostError::io(path, e))
}

/// A curve of the history's rows.
fn history_curve(
    history: &History,
    label: &str,
    color: usize,
    f: fn(&sph_core::Diagnostics) -> f64,
) -> Curve {
    Curve {
        label: label.into(),
        color: PALETTE[color],
        points: history.rows.iter().map(|d| (d.time, f(d))).collect(),
    }
}

/// Draws the history to `path`: energies on top, momentum below.
pub fn write_history_png(
    path: &Path,
    history: &History,
    title: &str,
    labels: &Labels,
) -> Result<()> {
    let h = history;
    let energy = Panel {
        y_label: labels.energy.clone(),
        curves: vec![
            history_curve(h, "kinetic", 0, |d| d.kinetic),
            history_curve(h, "internal", 1, |d| d.internal),
            history_curve(h, "potential", 2, |d| d.potential),
            history_curve(h, "total", 3, |d| d.total),
        ],
        y_range: None,
    };
    let momentum = Panel {
        y_label: labels.momentum.clone(),
        curves: vec![
            history_curve(h, "momentum x", 0, |d| d.momentum[0]),
            history_curve(h, "momentum y", 1, |d| d.momentum[1]),
            history_curve(h, "momentum z", 2, |d| d.momentum[2]),
        ],
        y_range: None,
    };
    write_panels_png(path, title, &labels.time, &[energy, momentum])
}

/// Draws `rigid_walls.csv`'s table to `path`: each wall's normal and tangential force on top, its normal
/// impulse below.
pub fn write_walls_png(path: &Path, table: &Table, title: &str, labels: &Labels) -> Result<()> {
    let col = |name: &str| table.column(name).unwrap_or(0);
    let (wall, normal, tangential, impulse) = (
        col("wall"),
        col("normal_force"),
        col("tangential_force"),
        col("normal_impulse"),
    );
    let mut walls: Vec<i64> = table.rows.iter().map(|r| r[wall] as i64).collect();
    walls.sort_unstable();
    walls.dedup();
    let series = |w: i64, c: usize| -> Vec<(f64, f64)> {
        table
            .rows
            .iter()
            .filter(|r| r[wall] as i64 == w)
            .map(|r| (r[0], r[c]))
            .collect()
    };
    let (mut forces, mut impulses) = (Vec::new(), Vec::new());
    for (k, &w) in walls.iter().enumerate() {
        let color = PALETTE[(2 * k) % PALETTE.len()];
        forces.push(Curve {
            label: format!("wall {w} normal"),
            color,
            points: series(w, normal),
        });
        forces.push(Curve {
            label: format!("wall {w} tangential"),
            color: PALETTE[(2 * k + 1) % PALETTE.len()],
            points: series(w, tangential),
        });
        impulses.push(Curve {
            label: format!("wall {w}"),
            color,
            points: series(w, impulse),
        });
    }
    let panels = [
        Panel {
            y_label: format!("{} on the wall", labels.force),
            curves: forces,
            y_range: None,
        },
        Panel {
            y_label: format!("normal impulse ({})", labels.momentum),
            curves: impulses,
            y_range: None,
        },
    ];
    write_panels_png(path, title, &labels.time, &panels)
}

/// Draws `probes.csv`'s table to `path`: a panel per field (columns `NAME:FIELD`; `label` gives its axis
/// label), a curve per probe; a time no particle reached is left out of its curve.
pub fn write_probes_png(
    path: &Path,
    table: &Table,
    title: &str,
    labels: &Labels,
    label: &dyn Fn(&str) -> String,
) -> Result<()> {
    let mut panels: Vec<(String, Panel)> = Vec::new();
    for (c, column) in table.columns.iter().enumerate().skip(2) {
        let Some((name, field)) = column.split_once(':') else {
            continue;
        };
        let points: Vec<(f64, f64)> = table
            .rows
            .iter()
            .filter(|r| r[c].is_finite())
            .map(|r| (r[0], r[c]))
            .collect();
        let k = match panels.iter().position(|(f, _)| f == field) {
            Some(k) => k,
            None => {
                let panel = Panel {
                    y_label: label(field),
                    curves: Vec::new(),
                    y_range: None,
                };
                panels.push((field.to_string(), panel));
                panels.len() - 1
            }
        };
        let curves = &mut panels[k].1.curves;
        let color = PALETTE[curves.len() % PALETTE.len()];
        curves.push(Curve {
            label: name.to_string(),
            color,
            points,
        });
    }
    let panels: Vec<Panel> = panels
        .into_iter()
        .map(|(_, p)| p)
        .filter(|p| !visible(p).is_empty())
        .collect();
    write_panels_png(path, title, &labels.time, &panels)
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
                spin_moment: 0.0,
                active: 10,
                rho_min: 1.0,
                rho_max: 1.0,
                p_min: 0.0,
                p_max: 0.0,
                v_max: 0.0,
            });
        }
        let path = dir.join("history.png");
        let long = "a title far longer than the sheet is wide, ".repeat(6);
        write_history_png(&path, &h, &long, &Labels::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "temporary files left behind");
        // an empty history still draws
        write_history_png(&path, &History::default(), "empty", &Labels::default()).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn zero_curves_are_left_out_and_ticks_are_short() {
        let curve = |label: &str, scale: f64| Curve {
            label: label.into(),
            color: PALETTE[0],
            points: (0..10).map(|k| (k as f64, scale * k as f64)).collect(),
        };
        let panel = Panel {
            y_label: "momentum".into(),
            curves: vec![curve("x", 1.0), curve("y", 1e-15), curve("z", 0.0)],
            y_range: None,
        };
        let kept: Vec<&str> = visible(&panel).iter().map(|c| c.label.as_str()).collect();
        assert_eq!(kept, ["x"]);
        let zeros = Panel {
            y_label: "momentum".into(),
            curves: vec![curve("z", 0.0)],
            y_range: None,
        };
        assert!(visible(&zeros).is_empty());
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(1500.0, 1e3), "1500");
        assert_eq!(tick(2.5e-7, 1e-6), "2.5e-7");
        assert_eq!(tick(2e-5, 8e-5), "2e-5");
        assert_eq!(tick(-1.1e-16, 0.5), "0");
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(4990.6759, 4954.2), "4991");
        assert_eq!(tick(1.2275, 1.62), "1.228");
    }
}
