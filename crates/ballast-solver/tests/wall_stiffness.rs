//! The contacts on a wall counted by stiffness (what a servo's gain bound needs, PFC's Σk_n):
//! a contact of the reference stiffness counts exactly 1, a softer one its share.

mod common;
use common::*;

use ballast_core::Vec3;
use ballast_solver::BodyDef;

#[test]
fn soft_spheres_on_a_wall_count_by_their_stiffness() {
    let (k_stiff, k_soft, k_wall) = (4e7, 1.2e4, 1e8);
    let mut b = builder(
        vec![
            material("rock", k_stiff, k_stiff, 0.5, 0.0),
            material("wall", k_wall, k_wall, 0.0, 0.0),
            material("fine", k_soft, k_soft, 0.5, 0.0),
        ],
        1e-7,
    );
    let r = 0.01;
    // three stiff and five soft spheres, each pressed 1 µm into the floor, apart from each other
    for i in 0..8 {
        let material = if i < 3 { 0 } else { 2 };
        let x = 3.0 * r * i as f64;
        b.bodies
            .push(BodyDef::sphere(r, material, Vec3::new(x, 0.0, r - 1e-6)));
    }
    // one sphere off the floor, near enough to be a candidate but not touching
    b.bodies
        .push(BodyDef::sphere(r, 2, Vec3::new(30.0 * r, 0.0, r + 1e-4)));
    b.walls.push(plane(Vec3::zeros(), Vec3::z(), 1));
    let mut w = b.build().unwrap();
    w.step().unwrap();
    let series = |a: f64, b: f64| a * b / (a + b);
    let reference = series(k_stiff, k_wall);
    assert_eq!(w.wall_contact_count(0), 8);
    // the stiff contacts count exactly (a world of one stiffness gets the plain count, bit for bit)
    assert_eq!(w.wall_contacts_by_stiffness(0, reference).floor(), 3.0);
    let expected = 3.0 + 5.0 * series(k_soft, k_wall) / reference;
    let got = w.wall_contacts_by_stiffness(0, reference);
    assert!(
        (got - expected).abs() < 1e-12 * expected,
        "{got} against {expected}"
    );
    // against the soft pair's stiffness the soft ones count 1 each and the stiff ones thousands
    let soft = series(k_soft, k_wall);
    let got = w.wall_contacts_by_stiffness(0, soft);
    assert!(
        (got - (5.0 + 3.0 * reference / soft)).abs() < 1e-9 * got,
        "{got}"
    );
}
