//! ballast-io: Outputs: MCAP recordings, VTK for ParaView, bincode checkpoints, CSV/JSON.
