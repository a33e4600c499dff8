//! ballast-solver: The DEM kernel: bodies, clump rigid-body dynamics, integrator, damping, time step, parallel loops.
