//! ballast-boundary: Walls with prescribed motion, servo control and wall stress measurement.
