//! ballast-analysis: Curves, micromechanics and fits, fed only by ballast-core snapshots.
