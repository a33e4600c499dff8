//! A saved state read from a directory: `bodies.csv` + `contacts.csv` (ballast-core readers),
//! with an optional `state.json` saying where on the curve the state was taken.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ballast_core::snapshot::{read_bodies_csv, read_contacts_csv};
use ballast_core::{BodyRecord, ContactRecord, DataError};
use serde::{Deserialize, Serialize};

/// Optional `state.json` beside the CSV files.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StateInfo {
    /// Shear displacement of the box when the state was saved, mm.
    #[serde(default)]
    pub shear_displacement_mm: Option<f64>,
}

/// Bodies and contacts of one saved state.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Name of the state (its directory name).
    pub label: String,
    /// Bodies, as read.
    pub bodies: Vec<BodyRecord>,
    /// Contacts, as read; every body index names one of `bodies`.
    pub contacts: Vec<ContactRecord>,
    /// Optional metadata.
    pub info: StateInfo,
    index: HashMap<usize, usize>,
}

impl State {
    /// A state from records; fails when a contact names an unknown body.
    pub fn new(
        label: impl Into<String>,
        bodies: Vec<BodyRecord>,
        contacts: Vec<ContactRecord>,
    ) -> Result<Self, DataError> {
        let index: HashMap<usize, usize> =
            bodies.iter().enumerate().map(|(k, b)| (b.id, k)).collect();
        for (k, c) in contacts.iter().enumerate() {
            for id in std::iter::once(c.i).chain(c.j) {
                if !index.contains_key(&id) {
                    return Err(DataError::new(format!(
                        "contact {k} names unknown body {id}"
                    )));
                }
            }
        }
        Ok(Self {
            label: label.into(),
            bodies,
            contacts,
            info: StateInfo::default(),
            index,
        })
    }

    /// The body with id `id`.
    pub fn body(&self, id: usize) -> Option<&BodyRecord> {
        self.index.get(&id).map(|&k| &self.bodies[k])
    }

    /// Position of body `id` in `bodies`.
    pub fn body_index(&self, id: usize) -> Option<usize> {
        self.index.get(&id).copied()
    }

    /// Contacts between two bodies (wall contacts left out).
    pub fn body_contacts(&self) -> impl Iterator<Item = &ContactRecord> {
        self.contacts.iter().filter(|c| c.j.is_some())
    }
}

/// Is `dir` a state directory (holds `bodies.csv` and `contacts.csv`)?
pub fn is_state_dir(dir: &Path) -> bool {
    dir.join("bodies.csv").is_file() && dir.join("contacts.csv").is_file()
}

/// Read the state saved in `dir`. Errors name the file and line.
pub fn read_state(dir: &Path) -> Result<State, DataError> {
    if !dir.is_dir() {
        return Err(DataError::in_file(dir, "not a directory"));
    }
    let bodies_path = dir.join("bodies.csv");
    let contacts_path = dir.join("contacts.csv");
    for p in [&bodies_path, &contacts_path] {
        if !p.is_file() {
            return Err(DataError::in_file(p, "file not found"));
        }
    }
    let bodies = read_bodies_csv(&bodies_path)?;
    let contacts = read_contacts_csv(&contacts_path, Some(&bodies))?;
    let label = dir
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "state".into());
    let mut state = State::new(label, bodies, contacts).map_err(|e| e.with_file(&contacts_path))?;
    let info_path = dir.join("state.json");
    if info_path.is_file() {
        let text = std::fs::read_to_string(&info_path)
            .map_err(|e| DataError::in_file(&info_path, e.to_string()))?;
        state.info = serde_json::from_str(&text).map_err(|e| {
            DataError::at(&info_path, e.line(), format!("cannot read state info: {e}"))
        })?;
    }
    Ok(state)
}

/// The state directories of a run directory (`states/<label>/`), in order: by
/// `state.json` shear displacement when every state has one, else by label with embedded
/// numbers compared as numbers.
pub fn run_state_dirs(run_dir: &Path) -> Result<Vec<PathBuf>, DataError> {
    let states = run_dir.join("states");
    let entries =
        std::fs::read_dir(&states).map_err(|e| DataError::in_file(&states, e.to_string()))?;
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| is_state_dir(p))
        .collect();
    dirs.sort_by_key(|d| natural_key(d));
    Ok(dirs)
}

fn natural_key(p: &Path) -> Vec<(u64, String)> {
    let name = p
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut out = Vec::new();
    let mut text = String::new();
    let mut num = String::new();
    for ch in name.chars() {
        if ch.is_ascii_digit() {
            num.push(ch);
        } else {
            if !num.is_empty() {
                out.push((num.parse().unwrap_or(u64::MAX), std::mem::take(&mut text)));
                num.clear();
            }
            text.push(ch);
        }
    }
    out.push((num.parse().unwrap_or(0), text));
    out
}

/// Sort states by their recorded shear displacement when all have one (stable otherwise).
pub fn order_states(states: &mut [State]) {
    if states
        .iter()
        .all(|s| s.info.shear_displacement_mm.is_some())
    {
        states.sort_by(|a, b| {
            let (x, y) = (
                a.info.shear_displacement_mm.unwrap_or(0.0),
                b.info.shear_displacement_mm.unwrap_or(0.0),
            );
            x.total_cmp(&y)
        });
    }
}
