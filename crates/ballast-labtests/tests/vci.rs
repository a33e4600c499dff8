//! The Void Contaminant Index against the seeds' numbers (seed 001 Eq. 1 and Table 2, seed 002
//! Eq. 2, seed 004 Table 1).

#[allow(dead_code)]
#[path = "../src/vci.rs"]
mod vci;

use std::f64::consts::PI;
use vci::*;

/// Seed 001 Table 2: VCI %, V_fines/V_ballast, number of 1.5 mm-radius coal spheres in the
/// 300 × 300 × 200 mm box.
const TABLE_2: [(f64, f64, f64); 3] = [
    (20.0, 0.107, 72_833.0),
    (40.0, 0.214, 145_665.0),
    (70.0, 0.370, 252_113.0),
];

/// Void ratios that make Table 2 consistent: the specimen's e_b = 0.82 (porosity 0.45,
/// seed 001) and e_f = 0.533, i.e. e_b/(1 + e_f) = 0.535 = 0.107/0.20 = 0.214/0.40.
const E_B: f64 = 0.82;
const E_F: f64 = 0.533;

const BOX_M3: f64 = 0.3 * 0.3 * 0.2;

fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * PI * r.powi(3)
}

#[test]
fn mass_and_volume_fraction_forms_agree() {
    // Any specimen: V_T = 1 m³, ballast solids 0.55 m³, fines solids 0.05 m³.
    let (v_t, v_b, v_f) = (1.0, 0.55, 0.05);
    let ballast = IndexProperties {
        specific_gravity: 2.66,
        bulk_density_kg_m3: 0.0,
        void_ratio: (v_t - v_b) / v_b,
    };
    let fines = COAL.index;
    let (m_f, m_b) = (fines.specific_gravity * 1000.0 * v_f, 2660.0 * v_b);
    let by_mass = vci_percent_from_masses(&fines, &ballast, m_f, m_b).unwrap();
    let by_volume =
        vci_percent_from_volume_fractions(fines.void_ratio, v_f / v_t, v_b / v_t).unwrap();
    // Both are (1 + e_f)·V_f/(e_b·V_b)·100: they differ by rounding only.
    assert!((by_mass - by_volume).abs() < 1e-12 * by_mass);
    assert!((by_mass - (1.707 * 0.05 / 0.45 * 100.0)).abs() < 1e-12 * by_mass);
}

#[test]
fn table_2_volume_ratios_follow_from_e_b_0_82_and_e_f_0_533() {
    let specimen = BallastSpecimen::from_void_ratio(1.0, E_B).unwrap();
    for (vci_pct, ratio, _) in TABLE_2 {
        // What each row implies: (1 + e_f)/e_b = VCI/100 / ratio.
        let implied = vci_pct / 100.0 / ratio;
        let a = fines_for_vci(vci_pct, &specimen, E_F).unwrap();
        if vci_pct < 50.0 {
            // Rows 20 and 40 % need (1 + e_f)/e_b = 1.869 and are reproduced to their three
            // printed digits (±0.0005).
            assert!((implied - 1.869).abs() < 1e-3, "row {vci_pct}: {implied}");
            assert!(
                (a.solid_volume_ratio - ratio).abs() <= 5e-4,
                "row {vci_pct}"
            );
        } else {
            // Row 70 % implies 1.892: the printed 0.370 is 1.2 % below the line through the
            // other two (0.3745).
            assert!((implied - 1.892).abs() < 1e-3, "row {vci_pct}: {implied}");
            assert!(
                (a.solid_volume_ratio / ratio - 1.0).abs() < 0.013,
                "row {vci_pct}"
            );
        }
        // Back to the VCI through Eq. 1 with masses of the solid volumes.
        let (fines, ballast) = (
            IndexProperties {
                specific_gravity: 1.22,
                bulk_density_kg_m3: 0.0,
                void_ratio: E_F,
            },
            IndexProperties {
                specific_gravity: 2.66,
                bulk_density_kg_m3: 0.0,
                void_ratio: E_B,
            },
        );
        let back = vci_percent_from_masses(
            &fines,
            &ballast,
            1220.0 * a.solid_volume_m3,
            2660.0 * specimen.solid_volume_m3,
        )
        .unwrap();
        assert!((back - vci_pct).abs() < 1e-12 * vci_pct);
    }
}

#[test]
fn table_2_counts_in_the_300_mm_box() {
    let v_grain = sphere_volume(COAL.grain_radius_m);
    // The counts are proportional to the V_fines/V_ballast column, so each row implies the
    // same ballast solid volume V_b = n·v_grain/ratio = 9.62e-3 m³, within the three-digit
    // rounding of the ratios (±0.0005/0.107 = 0.5 %).
    let implied: Vec<f64> = TABLE_2.iter().map(|&(_, r, n)| n * v_grain / r).collect();
    for v in &implied {
        assert!((v / implied[0] - 1.0).abs() < 5e-3, "{v} vs {}", implied[0]);
    }
    // Assumption: the ballast sits at the specimen's porosity 0.45 (seed 001). Then
    // V_b = 9.62e-3 m³ is 0.55 × 17.5 dm³, a specimen 194 mm high in the 200 mm box;
    // over the full box the same porosity would give V_b = 9.90e-3 m³ (2.9 % more fines).
    let height_m = implied[0] / 0.55 / (0.3 * 0.3);
    assert!(
        (height_m - 0.1944).abs() < 1e-3,
        "specimen height {height_m} m"
    );
    let full_box = BallastSpecimen::from_porosity(0.55 * BOX_M3, 0.45).unwrap();
    let specimen = BallastSpecimen::from_porosity(implied[0], 0.45).unwrap();
    for (vci_pct, _, n_ref) in TABLE_2 {
        let (_, n) = fines_count_for_vci(vci_pct, &specimen, &coal_with(E_F)).unwrap();
        let (_, n_box) = fines_count_for_vci(vci_pct, &full_box, &coal_with(E_F)).unwrap();
        // 20 and 40 %: within the three-digit rounding of the ratio column (0.5 %); 70 %:
        // the row's own 1.2 % offset (see above).
        let tol = if vci_pct < 50.0 { 5e-3 } else { 1.3e-2 };
        assert!(
            (n as f64 / n_ref - 1.0).abs() < tol,
            "VCI {vci_pct}: {n} vs {n_ref}"
        );
        assert!(
            (n_box as f64 / n_ref - 1.0 - 0.029).abs() < tol,
            "full box {n_box}"
        );
    }
}

/// Coal with the void ratio that makes Table 2 consistent.
fn coal_with(e_f: f64) -> FinesPreset {
    let mut c = COAL;
    c.index.void_ratio = e_f;
    c
}

#[test]
fn presets_carry_the_seed_numbers() {
    assert_eq!(COAL.grain_radius_m, 1.5e-3);
    assert_eq!(COAL.particle_density_kg_m3, 1280.0);
    let c = COAL.contact.unwrap();
    assert_eq!((c.kn_n_m, c.ks_n_m, c.friction), (1.27e4, 1.27e4, 0.2));
    assert_eq!(2.0 * CLAY.grain_radius_m, 1.2e-3);
    assert_eq!(preset("clay").unwrap(), CLAY);
    // Seed 004 Table 1 is self-consistent (ρ_d = G_s·ρ_w/(1 + e)) to 0.1 % for ballast and
    // coal; for clay its bulk density is 3.7 % below what G_s and e give.
    for (p, tol) in [
        (BALLAST_SEED_004, 1e-3),
        (COAL.index, 1e-3),
        (CLAY.index, 0.04),
    ] {
        let rel = p.bulk_density_from_void_ratio_kg_m3() / p.bulk_density_kg_m3 - 1.0;
        assert!(rel.abs() < tol, "{p:?}: {rel}");
    }
}

#[test]
fn a_specimen_from_porosity_has_e_n_over_1_minus_n() {
    let s = BallastSpecimen::from_porosity(2.0, 0.45).unwrap();
    assert!((s.void_ratio - 0.45 / 0.55).abs() < 1e-15);
    assert!((s.void_volume_m3() - 2.0 * 0.45 / 0.55).abs() < 1e-15);
    assert_eq!(fines_count(sphere_volume(1e-3) * 10.0, 1e-3).unwrap(), 10);
}

#[test]
fn bad_inputs_name_the_parameter() {
    let s = BallastSpecimen::from_void_ratio(1.0, 0.8).unwrap();
    let err = |r: Result<FinesAmount, VciError>| r.unwrap_err().0;
    assert!(err(fines_for_vci(-1.0, &s, 0.5)).contains("target_vci_percent"));
    assert!(err(fines_for_vci(120.0, &s, 0.5)).contains("exceeds the ballast voids"));
    assert!(err(fines_for_vci(20.0, &s, -0.1)).contains("fines_void_ratio"));
    assert!(BallastSpecimen::from_porosity(1.0, 1.0)
        .unwrap_err()
        .0
        .contains("porosity"));
    assert!(BallastSpecimen::from_void_ratio(-1.0, 0.8)
        .unwrap_err()
        .0
        .contains("solid_volume_m3"));
    assert!(fines_count(1.0, 0.0)
        .unwrap_err()
        .0
        .contains("grain_radius_m"));
    let b = BALLAST_SEED_004;
    assert!(vci_percent_from_masses(&COAL.index, &b, 1.0, 0.0)
        .unwrap_err()
        .0
        .contains("ballast_mass_kg"));
    assert!(vci_percent_from_masses(&COAL.index, &b, -1.0, 1.0)
        .unwrap_err()
        .0
        .contains("fines_mass_kg"));
    assert!(vci_percent_from_volume_fractions(0.5, 0.1, 1.0)
        .unwrap_err()
        .0
        .contains("ballast_volume_fraction"));
    assert!(vci_percent_from_volume_fractions(0.5, 0.6, 0.5)
        .unwrap_err()
        .0
        .contains("≤ 1"));
    assert!(preset("sand").unwrap_err().0.contains("sand"));
}
