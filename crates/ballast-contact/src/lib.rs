//! ballast-contact: Broad phase (multilevel grid, Verlet lists), narrow phase and contact laws.
