//! ballast-geometry: Meshes, watertightness checks, voxel fill, sphere packing into clump templates, mass properties, shape descriptors, angular particle generator.
