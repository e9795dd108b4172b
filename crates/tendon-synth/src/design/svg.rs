//! SVG schematic of one design in the style of Lee & Tsai's and Ludvig's schematic drawings
//! (Ludvig section 3, Fig. 4): the schematic manipulator has straight links of unit length, drawn as
//! segments from the base (hatched, left) to the fingertip; each joint is drawn as its pulleys
//! (concentric circles, radius to scale); each tendon starts at its motor on the left and passes
//! above (+1: positive force gives positive torque, joint axes out of the page), below (−1) or
//! through the axis (0, a degenerate pulley, marked by a dot) of each joint up to the last joint it
//! acts on, and is fixed to the link beyond it (square). Every pulley contact is labelled with its
//! radius in mm.

use super::figures::Design;
use std::fmt::Write;

const LINK: f64 = 210.0;
const LEFT: f64 = 90.0;
const CY: f64 = 190.0;
const R_MAX_PX: f64 = 62.0;
const COLORS: [&str; 8] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

/// The SVG text of `design`. `r_max` (m) is the radius drawn as the largest circle.
pub fn schematic(design: &Design, r_max: f64) -> String {
    let (m, n) = (design.tendons, design.joints);
    let width = LEFT + LINK * (n as f64 + 0.7) + 30.0;
    let legend_top = CY + R_MAX_PX + 70.0;
    let height = legend_top + 18.0 * (m as f64 + 1.0) + 10.0;
    let joint_x = |i: usize| LEFT + 60.0 + LINK * i as f64;
    let px = |r: f64| R_MAX_PX * r / r_max;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="12" y="24" font-size="15">{}</text>"#,
        escape(&format!(
            "design {} (rank {}): {}x{} structure, worst-case tendon force {:.1} N",
            design.id, design.rank, design.joints, design.tendons, design.peak_force
        ))
    );
    // Base (ground) with hatching.
    let bx = LEFT - 6.0;
    let _ = writeln!(
        s,
        r##"<line x1="{bx}" y1="{}" x2="{bx}" y2="{}" stroke="#333" stroke-width="3"/>"##,
        CY - R_MAX_PX - 20.0,
        CY + R_MAX_PX + 20.0
    );
    let mut y = CY - R_MAX_PX - 20.0;
    while y < CY + R_MAX_PX + 20.0 {
        let _ = writeln!(
            s,
            r##"<line x1="{bx}" y1="{y:.1}" x2="{:.1}" y2="{:.1}" stroke="#333" stroke-width="1"/>"##,
            bx - 10.0,
            y + 10.0
        );
        y += 12.0;
    }
    // Links.
    let tip = joint_x(n - 1) + LINK * 0.7;
    let _ = writeln!(
        s,
        r##"<line x1="{bx}" y1="{CY}" x2="{tip:.1}" y2="{CY}" stroke="#999" stroke-width="7" stroke-linecap="round"/>"##
    );
    // Pulleys: one circle per distinct radius at each joint.
    for i in 0..n {
        let mut radii: Vec<f64> = (0..m)
            .map(|j| design.radii[j][i])
            .filter(|&r| r > 0.0)
            .collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup();
        let x = joint_x(i);
        for r in radii.iter().rev() {
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{CY}" r="{:.1}" fill="#f4f4f4" stroke="#555" stroke-width="1.5"/>"##,
                px(*r)
            );
        }
        let _ = writeln!(
            s,
            r##"<circle cx="{x:.1}" cy="{CY}" r="3" fill="#333"/><text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">joint {}</text>"##,
            CY + R_MAX_PX + 40.0,
            i + 1
        );
    }
    // Half width of each joint's pulley stack (px).
    let half_width: Vec<f64> = (0..n)
        .map(|i| (0..m).map(|j| px(design.radii[j][i])).fold(8.0, f64::max) + 4.0)
        .collect();
    // Tendons.
    for j in 0..m {
        let color = COLORS[j % COLORS.len()];
        let lane = (j as f64 - (m as f64 - 1.0) / 2.0) * 4.0;
        let row = &design.structure[j];
        let reach = row.iter().rposition(|&e| e != 0).unwrap_or(0);
        let contact = |i: usize| -> f64 {
            let r = px(design.radii[j][i]);
            match row[i] {
                1 => CY - r - 2.0 - lane.abs(),
                -1 => CY + r + 2.0 + lane.abs(),
                _ => CY + lane,
            }
        };
        // Horizontal across each pulley (Lee & Tsai), straight transitions between joints.
        let mut pts = vec![(LEFT - 40.0, contact(0))];
        for i in 0..=reach {
            pts.push((joint_x(i) - half_width[i], contact(i)));
            pts.push((joint_x(i) + half_width[i], contact(i)));
        }
        let end = (joint_x(reach) + LINK * 0.45, contact(reach));
        pts.push(end);
        let path: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2"/>"#,
            path.join(" ")
        );
        let _ = writeln!(
            s,
            r#"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="{color}"/><circle cx="{:.1}" cy="{:.1}" r="5" fill="{color}"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">t{}</text>"#,
            end.0 - 4.0,
            end.1 - 4.0,
            pts[0].0,
            pts[0].1,
            pts[0].0 - 8.0 - 16.0 * (j % 2) as f64,
            pts[0].1 + 4.0,
            j + 1
        );
        for i in 0..=reach {
            let (x, y) = (joint_x(i), contact(i));
            if row[i] == 0 {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{x:.1}" cy="{y:.1}" r="2.5" fill="{color}"/>"#
                );
                continue;
            }
            let dy = if row[i] > 0 { -5.0 } else { 12.0 };
            let dx = 10.0 + 14.0 * (j % 3) as f64;
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="9" fill="{color}">{}</text>"#,
                x + dx,
                y + dy,
                mm(design.radii[j][i])
            );
        }
    }
    // Legend: one line per tendon.
    let _ = writeln!(
        s,
        r#"<text x="12" y="{legend_top:.1}" font-size="12">tendon: structure row, radii (mm), peak force over the task (N); radii labels in mm</text>"#
    );
    for j in 0..m {
        let row: Vec<String> = design.structure[j]
            .iter()
            .map(|e| format!("{e:+}"))
            .collect();
        let radii: Vec<String> = design.radii[j].iter().map(|&r| mm(r)).collect();
        let _ = writeln!(
            s,
            r#"<text x="12" y="{:.1}" font-size="12" fill="{}">{}</text>"#,
            legend_top + 18.0 * (j as f64 + 1.0),
            COLORS[j % COLORS.len()],
            escape(&format!(
                "t{}: [{}]  r = [{}]  peak {:.1} N",
                j + 1,
                row.join(" "),
                radii.join(", "),
                design.tendon_peak_forces[j]
            ))
        );
    }
    s.push_str("</svg>\n");
    s
}

/// A radius in mm without trailing zeros (`0` for no pulley).
fn mm(r: f64) -> String {
    let v = r * 1000.0;
    if (v - v.round()).abs() < 1e-9 {
        format!("{:.0}", v)
    } else {
        format!("{v:.1}")
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
