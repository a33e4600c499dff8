//! The contact network: contact counts by kind of body, coordination number and mechanical
//! coordination number.

use ballast_core::BodyKind;
use serde::{Deserialize, Serialize};

use crate::state::State;

/// Contacts counted by the kinds of the two bodies (seed 004 studies ballast fouled by fines).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactCounts {
    /// All rows of `contacts.csv`.
    pub total: usize,
    /// Contacts between two bodies.
    pub body_body: usize,
    /// Ballast (sphere or clump) against ballast.
    pub ballast_ballast: usize,
    /// Ballast against a fine.
    pub ballast_fines: usize,
    /// Fine against fine.
    pub fines_fines: usize,
    /// Body–body contacts that involve a grid node.
    pub grid: usize,
    /// Contacts of a body with a wall.
    pub walls: usize,
    /// Wall contacts of ballast bodies.
    pub ballast_walls: usize,
    /// Wall contacts of fines.
    pub fines_walls: usize,
}

/// Count the contacts of `state` by kind.
pub fn contact_counts(state: &State) -> ContactCounts {
    let kind = |id: usize| state.body(id).map(|b| b.kind).unwrap_or(BodyKind::Sphere);
    let mut n = ContactCounts {
        total: state.contacts.len(),
        ..Default::default()
    };
    for c in &state.contacts {
        let ki = kind(c.i);
        match c.j {
            None => {
                n.walls += 1;
                if ki.is_ballast() {
                    n.ballast_walls += 1;
                } else if ki == BodyKind::Fine {
                    n.fines_walls += 1;
                }
            }
            Some(j) => {
                n.body_body += 1;
                let kj = kind(j);
                let fine = |k: BodyKind| k == BodyKind::Fine;
                if ki == BodyKind::Grid || kj == BodyKind::Grid {
                    n.grid += 1;
                } else if ki.is_ballast() && kj.is_ballast() {
                    n.ballast_ballast += 1;
                } else if fine(ki) && fine(kj) {
                    n.fines_fines += 1;
                } else {
                    n.ballast_fines += 1;
                }
            }
        }
    }
    n
}

/// Coordination number CN = 2·Nc/Np (seed 004, Eq. 6) of the bodies selected by `keep`,
/// counting the body–body contacts whose two bodies are both selected. `None` when no body is
/// selected.
pub fn coordination_number(state: &State, keep: impl Fn(BodyKind) -> bool) -> Option<f64> {
    let np = state.bodies.iter().filter(|b| keep(b.kind)).count();
    if np == 0 {
        return None;
    }
    let sel = |id: usize| state.body(id).is_some_and(|b| keep(b.kind));
    let nc = state
        .body_contacts()
        .filter(|c| sel(c.i) && c.j.is_some_and(sel))
        .count();
    Some(2.0 * nc as f64 / np as f64)
}

/// Result of removing rattlers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MechanicalNetwork {
    /// Bodies left once rattlers are removed.
    pub bodies: usize,
    /// Body–body contacts among them.
    pub contacts: usize,
    /// Bodies removed as rattlers.
    pub rattlers: usize,
    /// 2·contacts/bodies, `None` when no body is left.
    pub coordination_number: Option<f64>,
}

/// Mechanical coordination number: rattlers (bodies with fewer than 2 contacts) are removed
/// with their contacts, repeatedly, until every remaining body has at least 2; then
/// CN = 2·Nc/Np over what remains. A wall contact counts towards a body's number of contacts
/// (a body held by a wall and one neighbour carries load), but only body–body contacts enter Nc.
pub fn mechanical_network(state: &State) -> MechanicalNetwork {
    let nb = state.bodies.len();
    let ends: Vec<(usize, Option<usize>)> = state
        .contacts
        .iter()
        .filter_map(|c| {
            let i = state.body_index(c.i)?;
            let j = match c.j {
                Some(j) => Some(state.body_index(j)?),
                None => None,
            };
            Some((i, j))
        })
        .filter(|&(i, j)| j != Some(i))
        .collect();
    let mut alive = vec![true; nb];
    let mut live_contact = vec![true; ends.len()];
    let mut degree = vec![0usize; nb];
    let mut touching: Vec<Vec<usize>> = vec![Vec::new(); nb];
    for (k, &(i, j)) in ends.iter().enumerate() {
        degree[i] += 1;
        touching[i].push(k);
        if let Some(j) = j {
            degree[j] += 1;
            touching[j].push(k);
        }
    }
    let mut stack: Vec<usize> = (0..nb).filter(|&b| degree[b] < 2).collect();
    while let Some(b) = stack.pop() {
        if !alive[b] {
            continue;
        }
        alive[b] = false;
        for &k in &touching[b] {
            if !live_contact[k] {
                continue;
            }
            live_contact[k] = false;
            let (i, j) = ends[k];
            for other in std::iter::once(i).chain(j) {
                if other != b && alive[other] {
                    degree[other] -= 1;
                    if degree[other] < 2 {
                        stack.push(other);
                    }
                }
            }
        }
    }
    let bodies = alive.iter().filter(|&&a| a).count();
    let contacts = ends
        .iter()
        .zip(&live_contact)
        .filter(|((_, j), &live)| live && j.is_some())
        .count();
    MechanicalNetwork {
        bodies,
        contacts,
        rattlers: nb - bodies,
        coordination_number: (bodies > 0).then(|| 2.0 * contacts as f64 / bodies as f64),
    }
}
