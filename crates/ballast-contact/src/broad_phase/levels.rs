//! Binning of spheres into grid levels by size (Ogarko & Luding 2012, §2).
//!
//! A sphere's *search size* is `s = 2 r + skin`: two spheres of one level can only be listed if
//! their centres are closer than the level's largest `s`, so that is the level's cell size and
//! the same-level search never looks beyond the 3×3×3 neighbouring cells. Levels are
//! geometric in `s`: level `k` holds `s_min·ratio^k <= s < s_min·ratio^(k+1)`. Empty levels are
//! dropped, so a bimodal set gets exactly two levels.

use rayon::prelude::*;

/// At most this many levels; sizes beyond `s_min·ratio^(MAX_LEVELS-1)` share the top level
/// (still correct, since a level's cell is sized by its actual largest sphere). Also keeps the
/// 4-bit level field of a packed cell key below 15, so no key equals the hash table's empty mark.
pub(super) const MAX_LEVELS: usize = 12;

/// One level of the multilevel grid, as built for the current sphere set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelInfo {
    /// Edge of the cubic cells of this level, m (largest `2 r + skin` of its spheres).
    pub cell_m: f64,
    /// Largest radius of the level's spheres, m.
    pub max_radius_m: f64,
    /// Number of spheres in the level.
    pub spheres: usize,
}

/// Per-sphere raw level (before dropping empty levels) into `raw`, and the non-empty levels,
/// fine to coarse, with the map from raw to compact level index.
pub(super) fn bin(
    radii: &[f64],
    skin: f64,
    ratio: f64,
    raw: &mut Vec<u8>,
    levels: &mut Vec<LevelInfo>,
) -> [u8; MAX_LEVELS] {
    let s_min = radii
        .par_iter()
        .with_min_len(4096)
        .map(|&r| 2.0 * r + skin)
        .reduce(|| f64::INFINITY, f64::min);
    // Zero radii with zero skin would give s_min = 0; any positive base works then.
    let base = if s_min > 0.0 {
        s_min
    } else {
        f64::MIN_POSITIVE
    };
    let mut thresholds = [f64::INFINITY; MAX_LEVELS];
    for (k, t) in thresholds.iter_mut().enumerate().skip(1) {
        *t = base * ratio.powi(k as i32);
    }
    raw.clear();
    raw.resize(radii.len(), 0);
    raw.par_iter_mut()
        .with_min_len(4096)
        .zip(radii.par_iter())
        .for_each(|(l, &r)| {
            let s = 2.0 * r + skin;
            *l = thresholds[1..].iter().take_while(|&&t| s >= t).count() as u8;
        });
    let (max_r, count) = raw
        .par_iter()
        .with_min_len(4096)
        .zip(radii.par_iter())
        .fold(
            || ([f64::NEG_INFINITY; MAX_LEVELS], [0usize; MAX_LEVELS]),
            |(mut m, mut c), (&l, &r)| {
                m[l as usize] = m[l as usize].max(r);
                c[l as usize] += 1;
                (m, c)
            },
        )
        .reduce(
            || ([f64::NEG_INFINITY; MAX_LEVELS], [0usize; MAX_LEVELS]),
            |(mut m, mut c), (m2, c2)| {
                for k in 0..MAX_LEVELS {
                    m[k] = m[k].max(m2[k]);
                    c[k] += c2[k];
                }
                (m, c)
            },
        );
    levels.clear();
    let mut compact = [0u8; MAX_LEVELS];
    for k in 0..MAX_LEVELS {
        if count[k] == 0 {
            continue;
        }
        compact[k] = levels.len() as u8;
        let s = 2.0 * max_r[k] + skin;
        // The slight enlargement keeps the search box of the level's largest sphere (which has
        // a rounding margin) within 3 cells per axis; a positive size is needed for the
        // degenerate all-zero case.
        let cell = if s > 0.0 { s * (1.0 + 1e-8) } else { 1.0 };
        levels.push(LevelInfo {
            cell_m: cell,
            max_radius_m: max_r[k],
            spheres: count[k],
        });
    }
    compact
}
