//! Coordination number and rattler removal on small hand-built networks.

mod common;

use ballast_analysis::network::{contact_counts, coordination_number, mechanical_network};
use ballast_analysis::State;
use ballast_core::{BodyKind, Vec3};
use common::{body, contact, wall_contact};

fn state(kinds: &[BodyKind], pairs: &[(usize, usize)], walls: &[usize]) -> State {
    let bodies = kinds
        .iter()
        .enumerate()
        .map(|(k, &kind)| body(k, kind, [k as f64, 0.0, 0.0]))
        .collect();
    let mut contacts: Vec<_> = pairs
        .iter()
        .map(|&(i, j)| contact(i, j, Vec3::x(), 1.0))
        .collect();
    contacts.extend(walls.iter().map(|&i| wall_contact(i, 0)));
    State::new("test", bodies, contacts).unwrap()
}

#[test]
fn triangle_with_a_rattler_and_a_loose_pair() {
    let s = state(
        &[BodyKind::Clump; 6],
        &[(0, 1), (1, 2), (2, 0), (0, 3), (4, 5)],
        &[],
    );
    assert_eq!(coordination_number(&s, |_| true), Some(10.0 / 6.0));
    let m = mechanical_network(&s);
    assert_eq!((m.bodies, m.contacts, m.rattlers), (3, 3, 3));
    assert_eq!(m.coordination_number, Some(2.0));
}

#[test]
fn rattlers_are_removed_repeatedly() {
    // triangle 0-1-2 with a dangling chain 2-3-4: removing 4 leaves 3 with one contact
    let s = state(
        &[BodyKind::Sphere; 5],
        &[(0, 1), (1, 2), (2, 0), (2, 3), (3, 4)],
        &[],
    );
    let m = mechanical_network(&s);
    assert_eq!((m.bodies, m.contacts, m.rattlers), (3, 3, 2));
    // a ring of four holds together
    let ring = state(
        &[BodyKind::Sphere; 4],
        &[(0, 1), (1, 2), (2, 3), (3, 0)],
        &[],
    );
    assert_eq!(mechanical_network(&ring).coordination_number, Some(2.0));
    // a chain falls apart completely
    let chain = state(&[BodyKind::Sphere; 4], &[(0, 1), (1, 2), (2, 3)], &[]);
    let m = mechanical_network(&chain);
    assert_eq!((m.bodies, m.rattlers, m.coordination_number), (0, 4, None));
}

#[test]
fn wall_contacts_hold_a_body_but_are_not_counted_in_cn() {
    // body 3 touches body 0 and the floor: not a rattler; its wall contact is not in Nc
    let s = state(
        &[BodyKind::Clump; 4],
        &[(0, 1), (1, 2), (2, 0), (0, 3)],
        &[3],
    );
    assert_eq!(coordination_number(&s, |_| true), Some(2.0 * 4.0 / 4.0));
    let m = mechanical_network(&s);
    assert_eq!((m.bodies, m.contacts, m.rattlers), (4, 4, 0));
    assert_eq!(m.coordination_number, Some(2.0));
}

#[test]
fn contacts_are_split_by_kind() {
    use BodyKind::*;
    let s = state(
        &[Clump, Sphere, Fine, Fine, Grid],
        &[(0, 1), (0, 2), (2, 1), (2, 3), (4, 0)],
        &[0, 2, 3],
    );
    let n = contact_counts(&s);
    assert_eq!((n.total, n.body_body, n.walls), (8, 5, 3));
    assert_eq!(
        (n.ballast_ballast, n.ballast_fines, n.fines_fines, n.grid),
        (1, 2, 1, 1)
    );
    assert_eq!((n.ballast_walls, n.fines_walls), (1, 2));
    // ballast skeleton alone: one contact between two ballast bodies
    assert_eq!(coordination_number(&s, BodyKind::is_ballast), Some(1.0));
}
