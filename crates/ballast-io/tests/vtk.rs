//! VTK output read back with vtkio.

mod common;

use ballast_io::vtk::frame_file_name;
use ballast_io::VtkWriter;
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, PolyDataPiece, VertexNumbers};

fn piece(path: &std::path::Path) -> PolyDataPiece {
    let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
    match vtk.data {
        DataSet::PolyData { pieces, .. } => {
            assert_eq!(pieces.len(), 1);
            match pieces.into_iter().next().unwrap() {
                Piece::Inline(p) => *p,
                _ => panic!("piece not inline"),
            }
        }
        other => panic!("not PolyData: {other:?}"),
    }
}

fn cell_count(v: &Option<VertexNumbers>) -> usize {
    v.as_ref().map_or(0, |v| v.num_cells())
}

fn array(attrs: &[Attribute], name: &str) -> (u32, IOBuffer) {
    for a in attrs {
        if let Attribute::DataArray(d) = a {
            if d.name == name {
                return (d.elem.num_comp(), d.data.clone());
            }
        }
    }
    panic!(
        "no array '{name}' in {:?}",
        attrs.iter().map(|a| a.name()).collect::<Vec<_>>()
    );
}

fn f64s(b: IOBuffer) -> Vec<f64> {
    b.into_vec::<f64>().expect("Float64 array")
}
fn i64s(b: IOBuffer) -> Vec<i64> {
    b.into_vec::<i64>().expect("Int64 array")
}

#[test]
fn frames_read_back_with_expected_counts_and_values() {
    let d = common::temp_dir("vtk");
    let mut w = VtkWriter::new(d.join("vtk")).unwrap();
    let frames: Vec<_> = (0..3).map(common::frame).collect();
    for f in &frames {
        w.write_frame(f).unwrap();
    }
    w.finish().unwrap();
    let dir = d.join("vtk");

    for (k, f) in frames.iter().enumerate() {
        // spheres: one point and one vertex per sphere
        let p = piece(&dir.join(frame_file_name("spheres", k)));
        assert_eq!(p.num_points(), common::SPHERES);
        assert_eq!(cell_count(&p.verts), common::SPHERES);
        assert_eq!(cell_count(&p.lines) + cell_count(&p.polys), 0);
        let pts = f64s(p.points.clone());
        let want: Vec<f64> = f
            .spheres
            .iter()
            .flat_map(|s| s.center_m.iter().copied().collect::<Vec<_>>())
            .collect();
        assert_eq!(pts, want, "sphere centres, frame {k}");
        let (n, r) = array(&p.data.point, "radius_m");
        assert_eq!(n, 1);
        assert_eq!(
            f64s(r),
            f.spheres.iter().map(|s| s.radius_m).collect::<Vec<_>>()
        );
        let (n, v) = array(&p.data.point, "velocity_m_s");
        assert_eq!((n, f64s(v).len()), (3, 3 * common::SPHERES));
        let (_, b) = array(&p.data.point, "body_id");
        assert_eq!(i64s(b), vec![0, 0, 0, 1, 1, 1, 2]);
        let (_, m) = array(&p.data.point, "material");
        assert_eq!(i64s(m), vec![0, 0, 0, 1, 1, 1, 0]);

        // contacts: two points and one line per contact
        let p = piece(&dir.join(frame_file_name("contacts", k)));
        assert_eq!(p.num_points(), 2 * common::CONTACTS);
        assert_eq!(cell_count(&p.lines), common::CONTACTS);
        assert_eq!(cell_count(&p.verts) + cell_count(&p.polys), 0);
        let (_, fm) = array(&p.data.cell, "force_magnitude_n");
        let fm = f64s(fm);
        assert_eq!(fm.len(), common::CONTACTS);
        assert!((fm[0] - f.contacts[0].force_n().norm()).abs() < 1e-12);
        let (_, j) = array(&p.data.cell, "j");
        assert_eq!(i64s(j), vec![1, 2, -1, -1]);
        let (_, wall) = array(&p.data.cell, "wall");
        assert_eq!(i64s(wall), vec![-1, -1, 0, 2]);
        let (n, _) = array(&p.data.cell, "force_n");
        assert_eq!(n, 3);
        let (_, pf) = array(&p.data.point, "force_magnitude_n");
        assert_eq!(f64s(pf).len(), 2 * common::CONTACTS);
        // the first contact joins the centres of bodies 0 and 1
        let pts = f64s(p.points.clone());
        assert_eq!(&pts[..6], &[0.01, 0.0, 0.05, 0.04, 0.002, 0.05]);

        // walls: a quad per wall
        let p = piece(&dir.join(frame_file_name("walls", k)));
        assert_eq!(p.num_points(), 4 * common::WALLS);
        assert_eq!(cell_count(&p.polys), common::WALLS);
        let (_, plane) = array(&p.data.cell, "is_plane");
        assert_eq!(i64s(plane), vec![0, 0, 1]);
        // the first wall is the rectangle x = -0.15, |y| ≤ 0.15, |z - 0.1| ≤ 0.1
        let pts = f64s(p.points.clone());
        for c in pts[..12].chunks(3) {
            assert!((c[0] + 0.15).abs() < 1e-12, "{c:?}");
            assert!(
                (c[1].abs() - 0.15).abs() < 1e-12 && ((c[2] - 0.1).abs() - 0.1).abs() < 1e-12,
                "{c:?}"
            );
        }
        // the floor plane lies in z = 0
        assert!(pts[24..].chunks(3).all(|c| c[2].abs() < 1e-12));
    }

    // the series files list every frame, with its time
    for series in ballast_io::vtk::VTK_SERIES {
        let pvd = std::fs::read_to_string(dir.join(format!("{series}.pvd"))).unwrap();
        assert_eq!(pvd.matches("<DataSet ").count(), 3, "{pvd}");
        assert!(pvd.contains(&format!("file=\"{}\"", frame_file_name(series, 2))));
        assert!(pvd.contains("timestep=\"2e-3\""), "{pvd}");
    }
}

#[test]
fn an_empty_frame_is_still_valid() {
    let d = common::temp_dir("vtk-empty");
    let mut w = VtkWriter::new(&d).unwrap();
    w.write_frame(&ballast_io::Frame::new(0, 0.0)).unwrap();
    for series in ballast_io::vtk::VTK_SERIES {
        let p = piece(&d.join(frame_file_name(series, 0)));
        assert_eq!(p.num_points(), 0);
    }
}

#[test]
fn an_unwritable_directory_is_named_in_the_error() {
    let d = common::temp_dir("vtk-bad");
    let file = d.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let e = VtkWriter::new(file.join("sub"))
        .err()
        .expect("error")
        .to_string();
    assert!(e.contains("not-a-dir"), "{e}");
}
