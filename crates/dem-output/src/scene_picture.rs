//! A picture of a general scene's last state (`scene.svg`): the spheres seen along one axis, drawn far to
//! near (the painter's order) and shaded by depth, each rod's spheres in one colour, with the walls that the
//! view sees edge-on (planes along the view axis as lines, drums about it as circles). A person looks at it;
//! ParaView gets the VTK snapshots.
//!
//! The view axis: the axis of the first angle-of-repose measurement (a drum seen end-on), else the first
//! coordinate axis normal to gravity (a bed seen from the side), else z.

use crate::error::Result;
use crate::output::write_atomically;
use dem_core::{Spheres, Vec3};
use dem_scene::{GeneralScene, Measurement, WallShapeSpec};
use std::fmt::Write as _;
use std::path::Path;

/// Picture width and height, px.
const SIZE: f64 = 640.0;
/// Margin around the drawing, px.
const MARGIN: f64 = 24.0;

/// The unit view direction and the two screen axes (right, up) of a scene.
fn view(scene: &GeneralScene) -> (Vec3, Vec3, Vec3) {
    let along = scene
        .measurements
        .iter()
        .find_map(|m| match m {
            Measurement::AngleOfRepose { axis, .. } => Some(axis.normalize()),
            _ => None,
        })
        .or_else(|| {
            let g = scene.gravity;
            (g.norm() > 0.0).then(|| [Vec3::x(), Vec3::y()].into_iter().find(|a| a.dot(&g).abs() < 1e-12 * g.norm()))?
        })
        .unwrap_or(Vec3::z());
    // Up is against gravity where it lies in the picture's plane, else the next axis.
    let g = scene.gravity - along * along.dot(&scene.gravity);
    let up =
        if g.norm() > 0.0 { -g.normalize() } else { along.cross(&Vec3::x()).try_normalize(1e-9).unwrap_or(Vec3::y()) };
    let right = up.cross(&along).normalize();
    (along, right, up)
}

/// Writes `path`: the spheres of `spheres` at `time` as the scene is seen along its view axis.
pub fn write(path: &Path, scene: &GeneralScene, spheres: &Spheres, time: f64) -> Result<()> {
    let (along, right, up) = view(scene);
    let screen = |x: &Vec3| (x.dot(&right), x.dot(&up), x.dot(&along));
    let points: Vec<(f64, f64, f64)> = spheres.position.iter().map(screen).collect();
    // The frame: the spheres and the edge-on walls.
    let mut outlines = Vec::new();
    for wall in &scene.walls {
        match &wall.shape {
            WallShapeSpec::Drum { centre, axis, radius, .. } if axis.normalize().cross(&along).norm() < 1e-9 => {
                let (u, v, _) = screen(centre);
                outlines.push(Outline::Circle { u, v, radius: *radius });
            }
            WallShapeSpec::Plane { point, normal } if normal.dot(&along).abs() < 1e-9 * normal.norm() => {
                let (u, v, _) = screen(point);
                let n = Vec3::new(normal.dot(&right), normal.dot(&up), 0.0).normalize();
                outlines.push(Outline::Line { u, v, du: -n.y, dv: n.x });
            }
            _ => {}
        }
    }
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    let mut include = |u: f64, v: f64, r: f64| {
        lo = (lo.0.min(u - r), lo.1.min(v - r));
        hi = (hi.0.max(u + r), hi.1.max(v + r));
    };
    for (&(u, v, _), r) in points.iter().zip(&spheres.radius) {
        include(u, v, *r);
    }
    for outline in &outlines {
        if let Outline::Circle { u, v, radius } = outline {
            include(*u, *v, *radius);
        }
    }
    let extent = (hi.0 - lo.0).max(hi.1 - lo.1).max(f64::MIN_POSITIVE);
    let scale = (SIZE - 2.0 * MARGIN) / extent;
    let to_px = |u: f64, v: f64| (MARGIN + (u - lo.0) * scale, SIZE - MARGIN - (v - lo.1) * scale);
    let (near, far) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.2), b.max(p.2)));
    let mut order: Vec<usize> = (0..points.len()).collect();
    // The eye looks toward +`along`: the largest depth is the farthest, drawn first.
    order.sort_by(|&a, &b| points[b].2.total_cmp(&points[a].2));
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{SIZE}\" height=\"{SIZE}\" viewBox=\"0 0 {SIZE} {SIZE}\">"
    );
    let _ = writeln!(svg, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        svg,
        "<text x=\"{MARGIN}\" y=\"16\" font-family=\"sans-serif\" font-size=\"13\">t = {time:.4} s, {} spheres, \
         seen along ({:.2}, {:.2}, {:.2}); far spheres darker</text>",
        spheres.len(),
        along.x,
        along.y,
        along.z
    );
    for outline in &outlines {
        match *outline {
            Outline::Circle { u, v, radius } => {
                let (x, y) = to_px(u, v);
                let _ = writeln!(
                    svg,
                    "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"#444\" stroke-width=\"2\"/>",
                    radius * scale
                );
            }
            Outline::Line { u, v, du, dv } => {
                let reach = 2.0 * extent;
                let (x1, y1) = to_px(u - du * reach, v - dv * reach);
                let (x2, y2) = to_px(u + du * reach, v + dv * reach);
                let _ = writeln!(
                    svg,
                    "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"#444\" stroke-width=\"2\"/>"
                );
            }
        }
    }
    let _ = writeln!(svg, "<g stroke=\"#222\" stroke-width=\"0.4\">");
    for k in order {
        let (u, v, depth) = points[k];
        let (x, y) = to_px(u, v);
        // Hue by rod (golden-angle steps), lightness by depth: near spheres light, far ones dark.
        let hue = (f64::from(spheres.body[k]) * 137.508) % 360.0;
        let nearness = if far > near { (far - depth) / (far - near) } else { 1.0 };
        let lightness = 30.0 + 40.0 * nearness;
        let _ = writeln!(
            svg,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.2}\" fill=\"hsl({hue:.0},55%,{lightness:.0}%)\"/>",
            spheres.radius[k] * scale
        );
    }
    let _ = writeln!(svg, "</g>\n</svg>");
    write_atomically(path, |out| out.write_all(svg.as_bytes()))
}

/// A wall seen edge-on.
enum Outline {
    /// A drum about the view axis: centre and radius in screen coordinates, m.
    Circle { u: f64, v: f64, radius: f64 },
    /// A plane along the view axis: a point and the line's direction in screen coordinates.
    Line { u: f64, v: f64, du: f64, dv: f64 },
}
