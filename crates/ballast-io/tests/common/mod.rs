//! Small synthetic frames for the writer tests.
#![allow(dead_code)]

use ballast_core::{ContactRecord, SphereRecord, Vec3, WallRecord, WallShape};
use ballast_io::Frame;

/// Number of spheres, contacts and walls of [`frame`].
pub const SPHERES: usize = 7;
pub const CONTACTS: usize = 4;
pub const WALLS: usize = 3;

/// Frame `k`: 7 spheres in 3 bodies (2 materials), 4 contacts (2 with walls, one of them carrying no force), 2 rectangular
/// walls and a floor plane; positions move with `k`.
pub fn frame(k: u64) -> Frame {
    let kf = k as f64;
    let mut f = Frame::new(100 * k, 1e-3 * kf);
    for s in 0..SPHERES {
        let body = s / 3;
        f.spheres.push(SphereRecord {
            body,
            material: body % 2,
            center_m: Vec3::new(
                0.01 * s as f64 + 1e-4 * kf,
                0.002 * body as f64,
                0.05 - 1e-5 * kf,
            ),
            radius_m: 0.004 + 0.0005 * s as f64,
            velocity_m_s: Vec3::new(0.1, -0.01 * s as f64, 1e-3 * kf),
        });
    }
    f.body_centers_m = vec![
        Vec3::new(0.01, 0.0, 0.05),
        Vec3::new(0.04, 0.002, 0.05),
        Vec3::new(0.06, 0.004, 0.05),
    ];
    let c = |i, j, wall, fz: f64| ContactRecord {
        i,
        j,
        wall,
        point_m: Vec3::new(0.02, 0.0, 0.05),
        normal: Vec3::x(),
        normal_force_n: fz,
        tangential_force_n: Vec3::new(0.0, 0.1 * fz, 0.0),
    };
    f.contacts = vec![
        c(0, Some(1), None, 10.0 + kf),
        c(1, Some(2), None, 2.0),
        c(0, None, Some(0), 30.0),
        c(2, None, Some(2), 0.0),
    ];
    let rect = |index, point_m, normal, u_axis| WallRecord {
        index,
        shape: WallShape::Rectangle {
            u_axis,
            half_extents_m: [0.15, 0.1],
        },
        point_m,
        normal,
        force_n: Vec3::new(1.0, 0.0, -5.0 * kf),
    };
    f.walls = vec![
        rect(0, Vec3::new(-0.15, 0.0, 0.1), Vec3::x(), Vec3::y()),
        rect(1, Vec3::new(0.15, 0.0, 0.1), -Vec3::x(), Vec3::z()),
        WallRecord {
            index: 2,
            shape: WallShape::Plane,
            point_m: Vec3::zeros(),
            normal: Vec3::z(),
            force_n: Vec3::new(0.0, 0.0, -100.0),
        },
    ];
    f.set_scalar("shear_stress_kpa", 10.0 + kf);
    f.set_scalar("normal_stress_kpa", 51.0);
    f.set_scalar("servo_error", 1e-3 / (1.0 + kf));
    f
}

/// A fresh empty directory under the system temp dir.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ballast-io-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
