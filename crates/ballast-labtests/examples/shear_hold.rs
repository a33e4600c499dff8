//! Stress relaxation: shear a consolidated specimen to a displacement, stop the moving half,
//! and watch τ, σn and the plate while the servo holds σn. How fast τ falls once the box
//! stops says how much of it the motion was holding: a quasi-static test keeps it.
//!
//! `cargo run --release -p ballast-labtests --example shear_hold -- SCENE SPECIMEN V_M_S
//! STOP_MM HOLD_S > hold.csv` (SCENE a direct shear scene, SPECIMEN a `specimen.json` of
//! `shear run`). Writes `stage,time_s,shear_displacement_mm,shear_stress_kpa,
//! normal_stress_kpa,vertical_displacement_mm`, each row the mean over 1000 steps (τ, σn)
//! or the value at its end (the rest), time counted from the start of each stage.

use std::path::Path;

use ballast_labtests::{DirectShearScene, DirectShearTest, Specimen};

fn main() {
    if let Err(e) = run() {
        eprintln!("shear_hold: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 6 {
        return Err("usage: shear_hold SCENE SPECIMEN V_M_S STOP_MM HOLD_S".into());
    }
    // Each number must be finite and positive; the scene's own check then sees the velocity.
    let positive = |k: usize, what: &str| match args[k].parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        Ok(x) => Err(format!("{what} must be a positive number (got {x})")),
        Err(e) => Err(format!("{what} {:?}: {e}", args[k])),
    };
    let mut scene = DirectShearScene::from_file(Path::new(&args[1]))?;
    let specimen = Specimen::load(Path::new(&args[2]))?;
    scene.test.shear_velocity_m_s = positive(3, "V_M_S")?;
    scene.validate().map_err(|e| format!("{}: {e}", args[1]))?;
    let (stop_m, hold_s) = (positive(4, "STOP_MM")? * 1e-3, positive(5, "HOLD_S")?);
    if stop_m > scene.test.shear_displacement_m {
        return Err(format!(
            "STOP_MM {} is beyond the scene's test.shear_displacement_m ({} mm), which the box's walls cover",
            args[4],
            scene.test.shear_displacement_m * 1e3
        ));
    }
    let mut test = DirectShearTest::new(&scene, &specimen)?;
    let steps = test.consolidate(scene.test.consolidation_cap(test.world.dt_s))?;
    eprintln!(
        "consolidated in {steps} steps, creep {:.2e} m/s",
        test.consolidation_creep_m_s
    );
    println!("stage,time_s,shear_displacement_mm,shear_stress_kpa,normal_stress_kpa,vertical_displacement_mm");
    let dt = test.world.dt_s;
    let hold_steps = (hold_s / dt).round() as u64;
    let (mut k, mut shearing) = (0u64, true);
    let (mut tau, mut sigma) = (0.0, 0.0);
    loop {
        let s = test.step(shearing)?;
        k += 1;
        tau += s.shear_stress_pa;
        sigma += s.normal_stress_pa;
        let stop = shearing && s.shear_displacement_m >= stop_m;
        if k % 1000 == 0 || stop {
            let n = if k % 1000 == 0 { 1000 } else { k % 1000 } as f64;
            println!(
                "{},{:.6},{:.4},{:.3},{:.3},{:.5}",
                if shearing { "shear" } else { "hold" },
                k as f64 * dt,
                s.shear_displacement_m * 1e3,
                tau / n * 1e-3,
                sigma / n * 1e-3,
                s.vertical_displacement_m * 1e3
            );
            (tau, sigma) = (0.0, 0.0);
        }
        if stop {
            (shearing, k) = (false, 0);
        } else if !shearing && k == hold_steps {
            return Ok(());
        }
    }
}
