//! Mesh checks: finite vertices, valid indices, no degenerate faces, closed (every edge shared
//! by exactly two faces), consistently oriented with the normals outward.
//!
//! A closed mesh whose faces disagree in winding is repaired by flipping the faces that disagree
//! with their component's outward orientation (the one with positive signed volume), unless
//! [`Orientation::Refuse`] is asked for.

use ballast_core::{DataError, Vec3};

use crate::mesh::{Mesh, RawMesh, Units};

/// What to do with faces wound against their neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// Flip them so every component is outward-oriented.
    Repair,
    /// Refuse the mesh.
    Refuse,
}

/// What the check found and repaired.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshReport {
    /// Vertices.
    pub vertices: usize,
    /// Triangles.
    pub faces: usize,
    /// Connected components (a rock scan should have one).
    pub components: usize,
    /// Faces whose winding was reversed to make the mesh consistent and outward.
    pub flipped_faces: usize,
}

/// Check `raw` (coordinates in `units`) and return it in metres, outward-oriented.
pub fn check_mesh(
    raw: &RawMesh,
    units: Units,
    orientation: Orientation,
) -> Result<(Mesh, MeshReport), DataError> {
    if raw.vertices.is_empty() || raw.faces.is_empty() {
        return Err(DataError::new(format!(
            "empty mesh: {} vertices, {} faces",
            raw.vertices.len(),
            raw.faces.len()
        )));
    }
    let bad: Vec<usize> = (0..raw.vertices.len())
        .filter(|&k| raw.vertices[k].iter().any(|c| !c.is_finite()))
        .collect();
    if let Some(&first) = bad.first() {
        return Err(DataError::new(format!(
            "{} vertices with NaN or infinite coordinates (first: vertex {first})",
            bad.len()
        )));
    }
    let n = raw.vertices.len();
    if let Some((k, f)) = raw
        .faces
        .iter()
        .enumerate()
        .find(|(_, f)| f.iter().any(|&i| i as usize >= n))
    {
        return Err(DataError::new(format!(
            "face {k} refers to vertex {} but the mesh has {n} vertices",
            f.iter().max().unwrap_or(&0)
        )));
    }
    let s = units.metres_per_unit();
    let mesh = Mesh {
        vertices_m: raw
            .vertices
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]) * s)
            .collect(),
        faces: raw.faces.clone(),
    };
    check_degenerate(&mesh)?;
    let edges = edge_table(&mesh.faces);
    check_closed(&edges)?;
    orient(mesh, &edges, orientation)
}

fn check_degenerate(mesh: &Mesh) -> Result<(), DataError> {
    let (lo, hi) = mesh.bounds();
    let diag2 = (hi - lo).norm_squared();
    // area below 1e-12 of the squared size is round-off, not geometry
    let tiny = 1e-12 * diag2;
    let bad: Vec<usize> = (0..mesh.faces.len())
        .filter(|&k| {
            let [a, b, c] = mesh.faces[k];
            if a == b || b == c || a == c {
                return true;
            }
            let [p, q, r] = mesh.triangle(k);
            (q - p).cross(&(r - p)).norm() <= tiny
        })
        .collect();
    match bad.first() {
        Some(&first) => Err(DataError::new(format!(
            "{} degenerate faces (zero area or a repeated vertex), first: face {first}",
            bad.len()
        ))),
        None => Ok(()),
    }
}

/// One directed use of an undirected edge: (lo, hi, face, forward = face goes lo→hi).
type EdgeUse = (u32, u32, u32, bool);

fn edge_table(faces: &[[u32; 3]]) -> Vec<EdgeUse> {
    let mut e = Vec::with_capacity(faces.len() * 3);
    for (k, f) in faces.iter().enumerate() {
        for j in 0..3 {
            let (a, b) = (f[j], f[(j + 1) % 3]);
            e.push((a.min(b), a.max(b), k as u32, a < b));
        }
    }
    e.sort_unstable();
    e
}

/// Runs of equal (lo, hi) in the sorted edge table.
fn edge_groups(edges: &[EdgeUse]) -> impl Iterator<Item = &[EdgeUse]> {
    edges.chunk_by(|x, y| x.0 == y.0 && x.1 == y.1)
}

fn check_closed(edges: &[EdgeUse]) -> Result<(), DataError> {
    let (mut boundary, mut non_manifold) = (0usize, 0usize);
    for g in edge_groups(edges) {
        match g.len() {
            1 => boundary += 1,
            2 => {}
            _ => non_manifold += 1,
        }
    }
    if boundary > 0 {
        return Err(DataError::new(format!(
            "open mesh: {boundary} boundary edges (edges used by only one face)"
        )));
    }
    if non_manifold > 0 {
        return Err(DataError::new(format!(
            "non-manifold mesh: {non_manifold} edges shared by more than two faces"
        )));
    }
    Ok(())
}

fn orient(
    mut mesh: Mesh,
    edges: &[EdgeUse],
    orientation: Orientation,
) -> Result<(Mesh, MeshReport), DataError> {
    let nf = mesh.faces.len();
    // neighbours: (other face, same direction along the shared edge ⇒ windings disagree)
    let mut adj: Vec<Vec<(u32, bool)>> = vec![Vec::with_capacity(3); nf];
    for g in edge_groups(edges) {
        let (a, b) = (g[0], g[1]);
        let disagree = a.3 == b.3;
        adj[a.2 as usize].push((b.2, disagree));
        adj[b.2 as usize].push((a.2, disagree));
    }
    let mut flip: Vec<Option<bool>> = vec![None; nf];
    let mut components = 0;
    let mut inconsistent = 0usize;
    let mut stack = Vec::new();
    for seed in 0..nf {
        if flip[seed].is_some() {
            continue;
        }
        components += 1;
        let mut members = vec![seed];
        flip[seed] = Some(false);
        stack.push(seed);
        while let Some(f) = stack.pop() {
            let ff = flip[f].unwrap_or(false);
            for &(g, disagree) in &adj[f] {
                let want = ff ^ disagree;
                match flip[g as usize] {
                    None => {
                        flip[g as usize] = Some(want);
                        members.push(g as usize);
                        stack.push(g as usize);
                    }
                    Some(have) if have != want => {
                        return Err(DataError::new(format!(
                            "non-orientable mesh: faces {f} and {g} cannot be wound consistently"
                        )))
                    }
                    Some(_) => {}
                }
            }
        }
        // signed volume (divergence theorem) with the tentative flips; outward ⇔ positive
        let mut vol6 = 0.0;
        for &f in &members {
            let [p, q, r] = mesh.triangle(f);
            let v = p.dot(&q.cross(&r));
            vol6 += if flip[f] == Some(true) { -v } else { v };
        }
        let invert = vol6 < 0.0;
        for &f in &members {
            let fl = flip[f].unwrap_or(false) ^ invert;
            flip[f] = Some(fl);
            if fl {
                inconsistent += 1;
                mesh.faces[f].swap(1, 2);
            }
        }
    }
    if inconsistent > 0 && orientation == Orientation::Refuse {
        return Err(DataError::new(format!(
            "inconsistent orientation: {inconsistent} of {nf} faces are wound against the outward orientation"
        )));
    }
    let report = MeshReport {
        vertices: mesh.vertices_m.len(),
        faces: nf,
        components,
        flipped_faces: inconsistent,
    };
    Ok((mesh, report))
}
