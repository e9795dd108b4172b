//! A small SVG plotting module: line plots and heat maps, enough for the figures of the
//! dexterity papers. Output is a self-contained SVG document.

use std::fmt::Write;

const W: f64 = 640.0;
const H: f64 = 440.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 130.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// One named curve of a [`LinePlot`].
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Dashed line.
    pub dashed: bool,
}

/// A line plot with linear axes.
#[derive(Debug, Clone)]
pub struct LinePlot {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
}

/// A heat map of `values[iy][ix]` over the grid `x` × `y`, optionally with log-scaled axes and
/// marked points.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Grid abscissae (increasing).
    pub x: Vec<f64>,
    /// Grid ordinates (increasing).
    pub y: Vec<f64>,
    /// Values, one row per y.
    pub values: Vec<Vec<f64>>,
    /// Logarithmic axes (labels at powers of ten).
    pub log: bool,
    /// Labelled markers (x, y, label).
    pub marks: Vec<(f64, f64, String)>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn header(title: &str, x_label: &str, y_label: &str) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">
<rect width="{W}" height="{H}" fill="white"/>
<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>
<text x="{}" y="{}" text-anchor="middle">{}</text>
<text transform="translate(18,{}) rotate(-90)" text-anchor="middle">{}</text>
"#,
        (LEFT + W - RIGHT) / 2.0,
        esc(title),
        (LEFT + W - RIGHT) / 2.0,
        H - 15.0,
        esc(x_label),
        (TOP + H - BOTTOM) / 2.0,
        esc(y_label)
    );
    s
}

/// "Nice" tick values covering [lo, hi].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 7.0)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * span {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

impl LinePlot {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let pts = self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1) = (0.0, 1.0);
        }
        y1 = if y1 > y0 { y1 * 1.05 } else { y0 + 1.0 };
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let sx = |x: f64| LEFT + (x - x0) / (x1 - x0).max(1e-300) * pw;
        let sy = |y: f64| TOP + ph - (y - y0) / (y1 - y0) * ph;
        let mut s = header(&self.title, &self.x_label, &self.y_label);
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
        );
        for t in ticks(x0, x1) {
            let _ = writeln!(
                s,
                r##"<line x1="{0:.1}" y1="{1}" x2="{0:.1}" y2="{2}" stroke="#ddd"/><text x="{0:.1}" y="{3}" text-anchor="middle">{4}</text>"##,
                sx(t),
                TOP,
                TOP + ph,
                TOP + ph + 16.0,
                t
            );
        }
        for t in ticks(y0, y1) {
            let _ = writeln!(
                s,
                r##"<line x1="{1}" y1="{0:.1}" x2="{2}" y2="{0:.1}" stroke="#ddd"/><text x="{3}" y="{4:.1}" text-anchor="end">{5}</text>"##,
                sy(t),
                LEFT,
                LEFT + pw,
                LEFT - 6.0,
                sy(t) + 4.0,
                t
            );
        }
        for (k, ser) in self.series.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let path: Vec<String> = ser
                .points
                .iter()
                .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
                .collect();
            let dash = if ser.dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2"{dash}/>"#,
                path.join(" ")
            );
            let ly = TOP + 10.0 + 20.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{color}" stroke-width="2"{dash}/><text x="{3}" y="{4}">{5}</text>"#,
                W - RIGHT + 10.0,
                ly,
                W - RIGHT + 35.0,
                W - RIGHT + 40.0,
                ly + 4.0,
                esc(&ser.name)
            );
        }
        s + "</svg>\n"
    }
}

/// Viridis-like colour ramp for t in [0, 1].
fn ramp(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |u: f64, v: f64| (u + f * (v - u)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

impl HeatMap {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let tr = |v: f64| if self.log { v.log10() } else { v };
        let (x0, x1) = (tr(self.x[0]), tr(*self.x.last().unwrap_or(&1.0)));
        let (y0, y1) = (tr(self.y[0]), tr(*self.y.last().unwrap_or(&1.0)));
        let (pw, ph) = (W - LEFT - RIGHT, H - TOP - BOTTOM);
        let sx = |x: f64| LEFT + (tr(x) - x0) / (x1 - x0) * pw;
        let sy = |y: f64| TOP + ph - (tr(y) - y0) / (y1 - y0) * ph;
        let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in self.values.iter().flatten().filter(|v| v.is_finite()) {
            vmin = vmin.min(*v);
            vmax = vmax.max(*v);
        }
        if vmax <= vmin {
            vmax = vmin + 1.0;
        }
        let mut s = header(&self.title, &self.x_label, &self.y_label);
        let (nx, ny) = (self.x.len(), self.y.len());
        let cw = pw / nx as f64;
        let chh = ph / ny as f64;
        for (iy, row) in self.values.iter().enumerate() {
            for (ix, &v) in row.iter().enumerate() {
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                    LEFT + ix as f64 * cw,
                    TOP + ph - (iy + 1) as f64 * chh,
                    cw + 0.3,
                    chh + 0.3,
                    ramp((v - vmin) / (vmax - vmin))
                );
            }
        }
        let axis_ticks = |lo: f64, hi: f64| -> Vec<f64> {
            if self.log {
                (lo.ceil() as i32..=hi.floor() as i32)
                    .map(|e| 10f64.powi(e))
                    .collect()
            } else {
                ticks(lo, hi)
            }
        };
        for t in axis_ticks(x0, x1) {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
                sx(t),
                TOP + ph + 16.0,
                t
            );
        }
        for t in axis_ticks(y0, y1) {
            let _ = writeln!(
                s,
                r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                LEFT - 6.0,
                sy(t) + 4.0,
                t
            );
        }
        for (x, y, label) in &self.marks {
            let _ = writeln!(
                s,
                r#"<circle cx="{0:.1}" cy="{1:.1}" r="4" fill="none" stroke="red" stroke-width="2"/><text x="{2:.1}" y="{3:.1}" fill="red">{4}</text>"#,
                sx(*x),
                sy(*y),
                sx(*x) + 6.0,
                sy(*y) - 6.0,
                esc(label)
            );
        }
        // Colour bar.
        let bx = W - RIGHT + 20.0;
        for k in 0..50 {
            let t = k as f64 / 49.0;
            let _ = writeln!(
                s,
                r#"<rect x="{bx}" y="{:.2}" width="18" height="{:.2}" fill="{}"/>"#,
                TOP + ph * (1.0 - t) - ph / 50.0,
                ph / 50.0 + 0.5,
                ramp(t)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{0}" y="{1}">{2:.3}</text><text x="{0}" y="{3}">{4:.3}</text>"#,
            bx + 22.0,
            TOP + 10.0,
            vmax,
            TOP + ph,
            vmin
        );
        s + "</svg>\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_documents_are_well_formed_enough() {
        let lp = LinePlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "a<b".into(),
                points: vec![(0.0, 0.0), (1.0, 2.0)],
                dashed: true,
            }],
        };
        let s = lp.to_svg();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("a&lt;b") && s.contains("polyline"));
        let hm = HeatMap {
            title: "h".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            x: vec![0.1, 1.0, 10.0],
            y: vec![0.1, 1.0, 10.0],
            values: vec![vec![0.0, 1.0, 2.0]; 3],
            log: true,
            marks: vec![(1.0, 1.0, "A".into())],
        };
        let s = hm.to_svg();
        assert_eq!(s.matches("<rect").count(), 1 + 9 + 50);
        assert!(s.contains(">A</text>"));
    }
}
