//! ballast-labtests: Specimen preparation and lab-test scenes: direct shear.
