//! A world set up with values no run can use is refused with a message naming the field.

mod common;

use ballast_core::Vec3;
use common::{builder, material, sphere_at};

/// A negative, infinite or NaN Verlet skin is refused (it used to reach the broad phase's
/// assertion); zero is a valid skin (the list is rebuilt whenever anything moves).
#[test]
fn a_skin_fraction_that_no_list_can_use_is_refused() {
    for bad in [-0.5, f64::INFINITY, f64::NAN] {
        let mut b = builder(vec![material("glass", 1e6, 1e6, 0.5, 0.0)], 1e-6);
        b.bodies
            .push(sphere_at(0.01, 0, Vec3::zeros(), Vec3::zeros()));
        b.skin_fraction = bad;
        let e = b.build().expect_err("refused").to_string();
        assert!(e.contains("skin_fraction"), "{bad}: {e}");
    }
    let mut b = builder(vec![material("glass", 1e6, 1e6, 0.5, 0.0)], 1e-6);
    b.bodies
        .push(sphere_at(0.01, 0, Vec3::zeros(), Vec3::zeros()));
    b.skin_fraction = 0.0;
    assert!(b.build().is_ok());
}
