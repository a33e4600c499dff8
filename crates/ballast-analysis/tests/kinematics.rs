//! Rotations between states, vertical section and shear band.

mod common;

use ballast_analysis::kinematics::relative_rotation_deg;
use ballast_analysis::{rotation_stats, shear_band, vertical_section, State};
use ballast_core::{BodyKind, Quat, Vec3};
use proptest::prelude::*;

fn quat(axis: Vec3, angle_deg: f64) -> [f64; 4] {
    let q = Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle_deg.to_radians());
    [q.w, q.i, q.j, q.k]
}

proptest! {
    #[test]
    fn relative_rotation_is_the_applied_angle(
        angle in 0.0f64..179.0, ax in -1.0f64..1.0, ay in -1.0f64..1.0, az in 0.1f64..1.0,
        w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in 0.1f64..1.0,
    ) {
        let q1 = quat(Vec3::new(x, y, z), w * 180.0);
        let r = Quat::from_axis_angle(&nalgebra::Unit::new_normalize(Vec3::new(ax, ay, az)), angle.to_radians());
        let q1u = Quat::from_quaternion(nalgebra::Quaternion::new(q1[0], q1[1], q1[2], q1[3]));
        let q2 = r * q1u;
        // −q is the same orientation
        let got = relative_rotation_deg(q1, [-q2.w, -q2.i, -q2.j, -q2.k]).unwrap();
        prop_assert!((got - angle).abs() < 1e-6, "{got} vs {angle}");
    }
}

fn layered(earlier: bool) -> State {
    // 3 × 3 columns of ballast in 10 layers 20 mm apart; above z = 0.1 m the layers moved +10 mm
    let mut bodies = Vec::new();
    let mut id = 0;
    for layer in 0..10 {
        for col in 0..9 {
            let z = 0.01 + 0.02 * layer as f64;
            let moved = if !earlier && z > 0.1 { 0.01 } else { 0.0 };
            let mut b = common::body(
                id,
                BodyKind::Clump,
                [0.05 * (col % 3) as f64 + moved, 0.05 * (col / 3) as f64, z],
            );
            if !earlier {
                b.orientation = quat(Vec3::y(), if z > 0.1 { 20.0 } else { 4.0 });
                b.velocity_m_s = Vec3::new(if z > 0.1 { 1e-3 } else { 0.0 }, 0.0, 0.0);
            }
            bodies.push(b);
            id += 1;
        }
    }
    State::new(if earlier { "start" } else { "end" }, bodies, Vec::new()).unwrap()
}

#[test]
fn rotation_statistics_and_shear_band() {
    let (s0, s1) = (layered(true), layered(false));
    let r = rotation_stats(&s0, &s1, 1.0).unwrap();
    assert_eq!(r.bodies, 90);
    // 45 bodies turned 20°, 45 turned 4°
    assert!(
        (r.mean_deg - 12.0).abs() < 1e-9 && (r.std_deg - 8.0).abs() < 1e-9,
        "{r:?}"
    );
    assert_eq!(r.histogram.iter().map(|b| b.count).sum::<usize>(), 90);
    assert_eq!(r.histogram[20].count, 45);
    let band = shear_band(Some(&s0), &s1, 0.02).unwrap();
    assert!((band.z_m - 0.10).abs() < 1e-9, "{band:?}");
    assert_eq!(band.field, "displacement");
    let from_velocity = shear_band(None, &s1, 0.02).unwrap();
    assert!((from_velocity.z_m - 0.10).abs() < 1e-9);
    // the section through the middle (y = 0.05 m, ±10 mm) holds one column row in three
    let sec = vertical_section(Some(&s0), &s1, 0.01);
    assert_eq!(sec.len(), 30);
    assert!(sec
        .iter()
        .all(|p| (p.ux_m - if p.z_m > 0.1 { 0.01 } else { 0.0 }).abs() < 1e-12));
}
