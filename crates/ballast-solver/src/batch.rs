//! Runs of many steps ([`World::run_steps`]), which spare two streams of each step but the
//! last, with the bits of single steps.
//!
//! - The pair result records. In a sweep each touching pair adds its result to its bodies'
//!   sums as it comes (`scatter.rs`); its record in `contacts.out` (64 bytes, streamed past
//!   the caches) is read within the step only where a body of the pair gathers (a head's),
//!   and otherwise only after the step, by whoever asks for contact forces. Inside a run
//!   nobody asks between its steps.
//! - The pass over every sphere centre at the start of a step. The sweep writes and judges the
//!   centres of each chunk right after moving its bodies (`centres.rs`); inside a run nothing
//!   moves a body between two steps, so the next step starts from them.

use crate::{SolverError, World};

impl World {
    /// Advance `n` steps: the bits of `n` calls of [`World::step`], but only the last step
    /// writes every touching pair's result record (the contact forces that [`World::energy`],
    /// [`World::snapshot_contacts`] and checkpoints read), as PFC3D's `cycle N` or LAMMPS'
    /// `run N` report the state at the end. Nothing can change the world between the steps of
    /// a run, which is what lets a step start from the sphere centres the last one wrote.
    ///
    /// On an error the state is the one [`World::step`] leaves, except that when the failing
    /// step or the one before it left records out, no sphere pair keeps a record: the contact
    /// forces read then are the wall contacts' alone (the shear histories stay).
    pub fn run_steps(&mut self, n: u64) -> Result<(), SolverError> {
        for k in 0..n {
            self.scratch.more_steps_follow = k + 1 < n;
            let r = self.step();
            self.scratch.more_steps_follow = false;
            if r.is_err() {
                self.scratch.centres_written = None;
                if self.scratch.pair_results_stale {
                    self.contacts.forget_results();
                    self.scratch.pair_results_stale = false;
                }
                return r;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::test_scenes::swept_box;
    use ballast_core::Vec3;

    use crate::{SolverError, World, WorldBuilder};

    /// Every bit of the state, the contact records and the energy ledger.
    fn state(w: &World) -> String {
        let b = &w.bodies;
        format!(
            "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            b.pos,
            b.vel,
            b.omega,
            b.force,
            b.torque,
            b.q_wp,
            w.snapshot_contacts(),
            w.energy()
        )
    }

    fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(f)
    }

    /// Runs of steps give the bits and the contact records of single steps, with one block
    /// and with heads (2 and 3 threads), across neighbour-list rebuilds, with clumps among the
    /// spheres. A run that left out a record a head gathers, kept none at its end, placed a
    /// sphere centre wrongly or missed one (a head's), or judged the list wrongly, would
    /// differ.
    #[test]
    fn runs_give_the_bits_and_records_of_single_steps() {
        for damping in [0.0, 0.3] {
            let b = swept_box(damping);
            for threads in [1, 2, 3] {
                let (single, batched) = in_pool(threads, || {
                    let mut a = b.build().unwrap();
                    let mut c = b.build().unwrap();
                    let mut single = Vec::new();
                    let mut batched = Vec::new();
                    for n in [1, 24, 35, 40] {
                        for _ in 0..n {
                            a.step().unwrap();
                        }
                        c.run_steps(n).unwrap();
                        assert!(c.sweeps(), "the scene must sweep");
                        single.push(state(&a));
                        batched.push(state(&c));
                    }
                    assert!(c.rebuilds() > 2, "the runs must rebuild their lists");
                    assert!(!c.snapshot_contacts().is_empty());
                    (single, batched)
                });
                for (k, (s, r)) in single.iter().zip(&batched).enumerate() {
                    assert!(
                        s == r,
                        "damping {damping}, {threads} threads: run {k} differs from its steps"
                    );
                }
            }
        }
    }

    /// `b` with a domain just around its bodies' centres at the start, `margin_m` wider: the
    /// first body to leave it stops the run.
    fn boxed(b: &WorldBuilder, margin_m: f64) -> WorldBuilder {
        let x: Vec<Vec3> = b.bodies.iter().map(|d| d.position_m).collect();
        let lo = x.iter().fold(Vec3::repeat(f64::INFINITY), |a, p| a.inf(p));
        let hi = x.iter().fold(Vec3::repeat(-f64::INFINITY), |a, p| a.sup(p));
        let mut b = b.clone();
        b.domain_m = Some((lo - Vec3::repeat(margin_m), hi + Vec3::repeat(margin_m)));
        b
    }

    /// The step at which `b` fails, step by step, and its error.
    fn failing_step(b: &WorldBuilder) -> Option<(u64, String)> {
        let mut w = b.build().unwrap();
        for _ in 0..200 {
            if let Err(e) = w.step() {
                return Some((w.step, e.to_string()));
            }
        }
        None
    }

    /// A run that fails inside stops at the step and with the error of single steps, with the
    /// same bodies, and keeps no stale pair record: its sphere pairs have none, the walls
    /// theirs.
    #[test]
    fn a_failed_run_keeps_no_stale_records() {
        // The bodies move at random at about 0.3 m/s: some leave a box this much wider than
        // theirs a few steps in.
        let b = [1e-6, 3e-6, 1e-5, 3e-5, 1e-4]
            .into_iter()
            .map(|m| boxed(&swept_box(0.0), m))
            .find(|b| matches!(failing_step(b), Some((s, _)) if (3..100).contains(&s)))
            .expect("a margin the run passes for a few steps");
        let (at, message) = failing_step(&b).unwrap();
        in_pool(2, || {
            let mut a = b.build().unwrap();
            while a.step().is_ok() {}
            let mut c = b.build().unwrap();
            let e = c.run_steps(1000).unwrap_err();
            assert!(matches!(e, SolverError::Unstable { .. }), "{e}");
            assert_eq!((c.step, e.to_string()), (at, message));
            let (ba, bc) = (&a.bodies, &c.bodies);
            assert_eq!(
                format!("{:?}", (&ba.pos, &ba.vel)),
                format!("{:?}", (&bc.pos, &bc.vel))
            );
            let pairs = |w: &World| {
                let contacts = w.snapshot_contacts();
                let to_bodies = contacts.iter().filter(|r| r.j.is_some()).count();
                (to_bodies, contacts.len() - to_bodies)
            };
            let (pa, pc) = (pairs(&a), pairs(&c));
            assert!(pa.0 > 0, "single steps keep their pair records");
            assert_eq!(
                pc,
                (0, pa.1),
                "the run: no sphere pair records, every wall's"
            );
        });
    }
}
