//! A picture of a template: three orthographic views (top x–y, front x–z, side y–z) of the mesh
//! outline (silhouette edges over the filled projection) with the spheres drawn in. Plain SVG.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use ballast_core::{ClumpTemplate, DataError, Vec3};

use crate::mesh::Mesh;

const PANEL: f64 = 300.0;
const TOP: f64 = 40.0;

/// SVG text of the three views; `mesh` in the template frame (centroid at the origin).
pub fn template_svg(mesh: &Mesh, template: &ClumpTemplate) -> String {
    let views: [(usize, usize, usize, &str); 3] = [
        (0, 1, 2, "top (x right, y up)"),
        (0, 2, 1, "front (x right, z up)"),
        (1, 2, 0, "side (y right, z up)"),
    ];
    let reach = mesh
        .vertices_m
        .iter()
        .map(|v| v.amax())
        .chain(
            template
                .spheres
                .iter()
                .map(|s| Vec3::from(s.center_m).amax() + s.radius_m),
        )
        .fold(0.0, f64::max);
    let scale = 0.45 * PANEL / reach.max(1e-12);
    let mut svg = String::new();
    let w = 3.0 * PANEL;
    let h = PANEL + TOP + 30.0;
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let subtitle = match &template.fidelity {
        Some(f) => format!(
            "{} spheres, coverage {:.1} %, inertia error {:.1} %",
            template.spheres.len(),
            100.0 * f.volume_coverage,
            100.0 * f.inertia_error
        ),
        None => format!("{} spheres", template.spheres.len()),
    };
    let _ = writeln!(
        svg,
        r#"<text x="10" y="22" font-size="16">{} — {subtitle}; 1 mm = {:.2} px</text>"#,
        xml(&template.name),
        scale * 1e-3
    );
    let edges = edge_faces(mesh);
    for (p, &(a, b, depth, label)) in views.iter().enumerate() {
        let ox = p as f64 * PANEL + PANEL / 2.0;
        let oy = TOP + PANEL / 2.0;
        let pt = |v: &Vec3| (ox + scale * v[a], oy - scale * v[b]);
        let _ = writeln!(
            svg,
            r##"<rect x="{}" y="{TOP}" width="{PANEL}" height="{PANEL}" fill="none" stroke="#ccc"/>"##,
            p as f64 * PANEL
        );
        // facing the viewer: the normal has a positive component along the depth axis
        let facing: Vec<bool> = (0..mesh.faces.len())
            .map(|f| {
                let [x, y, z] = mesh.triangle(f);
                (y - x).cross(&(z - x))[depth] > 0.0
            })
            .collect();
        if mesh.faces.len() <= 20_000 {
            let _ = write!(svg, r##"<path fill="#e4e0d8" stroke="none" d=""##);
            for f in (0..mesh.faces.len()).filter(|&f| facing[f]) {
                let [x, y, z] = mesh.triangle(f).map(|v| pt(&v));
                let _ = write!(
                    svg,
                    "M{:.1} {:.1}L{:.1} {:.1}L{:.1} {:.1}Z",
                    x.0, x.1, y.0, y.1, z.0, z.1
                );
            }
            let _ = writeln!(svg, r#""/>"#);
        }
        let _ = write!(
            svg,
            r##"<path fill="none" stroke="#333" stroke-width="1.2" d=""##
        );
        for (&(i, j), fs) in &edges {
            if fs.len() == 2 && facing[fs[0]] != facing[fs[1]] {
                let (x, y) = (
                    pt(&mesh.vertices_m[i as usize]),
                    pt(&mesh.vertices_m[j as usize]),
                );
                let _ = write!(svg, "M{:.1} {:.1}L{:.1} {:.1}", x.0, x.1, y.0, y.1);
            }
        }
        let _ = writeln!(svg, r#""/>"#);
        for s in &template.spheres {
            let (cx, cy) = pt(&Vec3::from(s.center_m));
            let _ = writeln!(
                svg,
                r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="#3a6ea5" fill-opacity="0.18" stroke="#3a6ea5" stroke-width="0.8"/>"##,
                scale * s.radius_m
            );
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="13" text-anchor="middle">{label}</text>"#,
            ox,
            TOP + PANEL + 20.0
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Write [`template_svg`] to `path`.
pub fn write_template_svg(
    mesh: &Mesh,
    template: &ClumpTemplate,
    path: &Path,
) -> Result<(), DataError> {
    std::fs::write(path, template_svg(mesh, template))
        .map_err(|e| DataError::in_file(path, format!("cannot write picture: {e}")))
}

fn edge_faces(mesh: &Mesh) -> BTreeMap<(u32, u32), Vec<usize>> {
    let mut m: BTreeMap<(u32, u32), Vec<usize>> = BTreeMap::new();
    for (f, t) in mesh.faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            m.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    m
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
