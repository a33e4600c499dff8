//! Benchmark: coal fines (1.5 mm radius) placed at a target VCI in a full-size synthetic
//! specimen of the 300 × 300 × 200 mm box (3000 clumps of 15 spheres, equal-volume diameter
//! about 18.5 mm on a jittered lattice, porosity 0.45 by template volume).
//!
//! `cargo run --release -p ballast-labtests --example place_fines -- [VCI %] [e_f]`
//! (defaults 40 and the coal preset's 0.707; seed 001 Table 2's counts need e_f = 0.533).

use std::path::Path;
use std::time::Instant;

use ballast_core::{ClumpTemplate, Rng};
use ballast_labtests::fines::{place_fines, FinesError, FinesOptions};
use ballast_labtests::vci::COAL;
use ballast_labtests::{Specimen, SpecimenParticle};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let vci: f64 = args.get(1).map_or(40.0, |s| s.parse().expect("VCI %"));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/templates/ballast9");
    let templates: Vec<ClumpTemplate> = (1..=9)
        .map(|k| ClumpTemplate::from_json_file(&dir.join(format!("rock0{k}.json"))).unwrap())
        .collect();
    let (l, b, h) = (0.3, 0.3, 0.2);
    let n = 3000;
    let v_clump = 0.55 * l * b * h / n as f64;
    let mut rng = Rng::new(1);
    let (nx, ny, nz) = (15usize, 15usize, 14usize);
    let mut particles = Vec::with_capacity(n);
    'fill: for iz in 0..nz {
        for iy in 0..ny {
            for ix in 0..nx {
                if particles.len() == n {
                    break 'fill;
                }
                let t = rng.below(templates.len());
                let s = (v_clump / templates[t].mass_properties().volume_m3).cbrt();
                let j = |i: usize, m: usize, e: f64, rng: &mut Rng| {
                    (i as f64 + 0.5 + 0.3 * (rng.uniform() - 0.5)) * e / m as f64
                };
                particles.push(SpecimenParticle {
                    template: Some(t),
                    scale: s,
                    position_m: [
                        j(ix, nx, l, &mut rng),
                        j(iy, ny, b, &mut rng),
                        j(iz, nz, h, &mut rng),
                    ],
                    orientation: rng.unit_quaternion(),
                });
            }
        }
    }
    let mut sp = Specimen {
        length_m: l,
        width_m: b,
        height_m: h,
        plate_z_m: h,
        porosity: 0.0,
        templates,
        particles,
        geogrid_positions_m: None,
    };
    sp.porosity = 1.0 - sp.solid_volume_m3() / (l * b * h);
    let mut o = FinesOptions::from_preset(&COAL, 1);
    if let Some(e) = args.get(2) {
        o.fines_void_ratio = e.parse().expect("e_f");
    }
    let (clumps, spheres) = sp.counts();
    println!(
        "specimen: {clumps} clumps, {spheres} spheres, porosity {:.3}",
        sp.porosity
    );
    let t = Instant::now();
    let r = place_fines(&sp, vci, &o);
    let dt = t.elapsed().as_secs_f64();
    match r {
        Ok(f) => println!(
            "placed {} fines (target {}) at VCI {:.3} % (target {vci}) in {dt:.2} s, {} \
             candidates; max overlap ballast {:.1e} m, walls {:.1e} m, fines {:.1e} m",
            f.count,
            f.target_count,
            f.vci_percent_reached,
            f.attempts,
            f.max_overlap_with_ballast_m,
            f.max_overlap_with_walls_m,
            f.max_overlap_between_fines_m
        ),
        Err(FinesError::Unreachable { placement, .. }) => println!(
            "jammed after {} of {} fines at VCI {:.2} % in {dt:.2} s ({} candidates)",
            placement.count,
            placement.target_count,
            placement.vci_percent_reached,
            placement.attempts
        ),
        Err(e) => println!("error: {e}"),
    }
}
