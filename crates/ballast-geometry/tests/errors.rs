//! Bad meshes give clear errors naming the file and the defect, never a panic; all readers agree.

mod common;

use std::path::Path;

use ballast_geometry::{check_mesh, load_mesh, mesh_mass, Orientation, RawMesh, Units};
use common::*;

fn write_ascii_ply(raw: &RawMesh, header_vertices: usize) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {header_vertices}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        raw.faces.len()
    );
    for v in &raw.vertices {
        s += &format!("{} {} {}\n", v[0], v[1], v[2]);
    }
    for f in &raw.faces {
        s += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    s
}

fn binary_ply(raw: &RawMesh, big: bool) -> Vec<u8> {
    let enc = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut b = format!(
        "ply\nformat {enc} 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        raw.vertices.len(),
        raw.faces.len()
    )
    .into_bytes();
    for v in &raw.vertices {
        for c in v {
            b.extend(if big {
                c.to_be_bytes()
            } else {
                c.to_le_bytes()
            });
        }
    }
    for f in &raw.faces {
        b.push(3);
        for i in f {
            b.extend(if big {
                i.to_be_bytes()
            } else {
                i.to_le_bytes()
            });
        }
    }
    b
}

fn stl_binary(raw: &RawMesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((raw.faces.len() as u32).to_le_bytes());
    for f in &raw.faces {
        b.extend([0u8; 12]);
        for &i in f {
            for c in raw.vertices[i as usize] {
                b.extend((c as f32).to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

fn stl_ascii(raw: &RawMesh) -> String {
    let mut s = String::from("solid box\n");
    for f in &raw.faces {
        s += "facet normal 0 0 0\nouter loop\n";
        for &i in f {
            let v = raw.vertices[i as usize];
            s += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid box\n"
}

fn obj(raw: &RawMesh) -> String {
    let mut s = String::from("# box\no box\n");
    for v in &raw.vertices {
        s += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    for f in &raw.faces {
        s += &format!("f {}/1 {}/1 {}/1\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}

fn save(name: &str, bytes: impl AsRef<[u8]>) -> std::path::PathBuf {
    let p = temp_path(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn err(path: &Path) -> String {
    let e = load_mesh(path, Units::Millimetre, Orientation::Refuse).expect_err("must be refused");
    let s = e.to_string();
    assert!(
        s.contains(path.file_name().unwrap().to_str().unwrap()),
        "error names the file: {s}"
    );
    s
}

#[test]
fn every_format_reads_the_same_box() {
    let raw = box_raw(30.0, 20.0, 10.0, [0.0; 3]);
    let files = [
        save("box_ascii.ply", write_ascii_ply(&raw, raw.vertices.len())),
        save("box_le.ply", binary_ply(&raw, false)),
        save("box_be.ply", binary_ply(&raw, true)),
        save("box_bin.stl", stl_binary(&raw)),
        save("box_ascii.stl", stl_ascii(&raw)),
        save("box.obj", obj(&raw)),
    ];
    for f in &files {
        let (m, rep) =
            load_mesh(f, Units::Millimetre, Orientation::Refuse).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(rep.faces, 12);
        assert_eq!(rep.vertices, 8, "{}: STL corners welded", f.display());
        // mm → m: 30×20×10 mm = 6e-6 m³
        assert!(
            (mesh_mass(&m).volume_m3 / 6e-6 - 1.0).abs() < 1e-9,
            "{}",
            f.display()
        );
    }
}

#[test]
fn open_mesh_counts_boundary_edges() {
    let mut raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    raw.faces.truncate(10); // one square side missing: its 4 rim edges are boundary
    let s = err(&save("open.ply", write_ascii_ply(&raw, 8)));
    assert!(s.contains("open mesh: 4 boundary edges"), "{s}");
}

#[test]
fn reversed_faces_are_repaired_or_refused() {
    let mut raw = box_raw(1.0, 2.0, 3.0, [0.0; 3]);
    raw.faces[3].swap(0, 1);
    raw.faces[7].swap(1, 2);
    let path = save("reversed.obj", obj(&raw));
    let s = err(&path);
    assert!(s.contains("inconsistent orientation: 2 of 12 faces"), "{s}");
    let (m, rep) = load_mesh(&path, Units::Metre, Orientation::Repair).unwrap();
    assert_eq!(rep.flipped_faces, 2);
    assert!((mesh_mass(&m).volume_m3 - 6.0).abs() < 1e-12);
    // an inside-out mesh is turned outward (all 12 flipped), positive volume
    let mut inv = box_raw(1.0, 2.0, 3.0, [0.0; 3]);
    inv.faces.iter_mut().for_each(|f| f.swap(0, 1));
    let (m, rep) = check_mesh(&inv, Units::Metre, Orientation::Repair).unwrap();
    assert_eq!(rep.flipped_faces, 12);
    assert!((mesh_mass(&m).volume_m3 - 6.0).abs() < 1e-12);
}

#[test]
fn degenerate_face_is_named() {
    let mut raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    raw.faces.push([0, 0, 1]);
    let s = err(&save("degenerate.ply", write_ascii_ply(&raw, 8)));
    assert!(
        s.contains("1 degenerate faces") && s.contains("face 12"),
        "{s}"
    );
    // collinear corners: zero area without a repeated index
    let mut raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    raw.vertices.push([0.5, 0.0, 0.0]);
    raw.faces.push([0, 8, 1]);
    let e = check_mesh(&raw, Units::Metre, Orientation::Repair).unwrap_err();
    assert!(e.message.contains("degenerate"), "{e}");
}

#[test]
fn nan_vertex_is_named() {
    let raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    let mut nan = raw.clone();
    nan.vertices[7][1] = f64::NAN;
    let s = err(&save("nan.ply", binary_ply(&nan, false)));
    assert!(
        s.contains("1 vertices with NaN") && s.contains("vertex 7"),
        "{s}"
    );
    // ascii "nan" is not a PLY number: refused at its line
    let text = write_ascii_ply(&raw, 8).replacen("1 1 1\n", "1 nan 1\n", 1);
    let s = err(&save("nan_ascii.ply", text));
    assert!(
        s.contains("nan_ascii.ply:") && s.contains("invalid PLY"),
        "{s}"
    );
    let text = obj(&raw).replacen("v 1 0 0", "v 1 NaN 0", 1);
    assert!(err(&save("nan.obj", text)).contains("NaN"));
}

#[test]
fn empty_files_are_refused() {
    for name in ["empty.ply", "empty.stl", "empty.obj"] {
        let s = err(&save(name, b""));
        assert!(s.contains("empty file"), "{s}");
    }
    let s = err(&save("nofaces.obj", "v 0 0 0\nv 1 0 0\n"));
    assert!(s.contains("empty mesh: 2 vertices, 0 faces"), "{s}");
}

#[test]
fn truncated_binaries_are_refused() {
    let raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    let stl = stl_binary(&raw);
    let s = err(&save("cut.stl", &stl[..stl.len() - 30]));
    assert!(s.contains("truncated") && s.contains("12 triangles"), "{s}");
    let s = err(&save("short.stl", &stl[..40]));
    assert!(s.contains("truncated"), "{s}");
    for big in [false, true] {
        let ply = binary_ply(&raw, big);
        let s = err(&save(&format!("cut_{big}.ply"), &ply[..ply.len() - 7]));
        assert!(s.contains("PLY"), "{s}");
    }
}

#[test]
fn wrong_element_counts_are_refused() {
    let raw = box_raw(1.0, 1.0, 1.0, [0.0; 3]);
    // header promises 9 vertices, 8 follow: the first face line is read as a vertex
    let s = err(&save("count9.ply", write_ascii_ply(&raw, 9)));
    assert!(s.contains("PLY"), "{s}");
    // header promises 7: the 8th vertex line is read as a face
    let s = err(&save("count7.ply", write_ascii_ply(&raw, 7)));
    assert!(s.contains("face 0: polygon with 1 vertices"), "{s}");
    // index past the end
    let mut bad = raw.clone();
    bad.faces[0][1] = 8;
    let s = err(&save("index.obj", obj(&bad)));
    assert!(s.contains("out of range") && s.contains(":"), "{s}");
    // ascii STL facet with 2 vertices
    let text = stl_ascii(&raw).replacen("vertex 0 0 0\n", "", 1);
    let s = err(&save("facet2.stl", text));
    assert!(s.contains("facet with 2 vertices"), "{s}");
}
