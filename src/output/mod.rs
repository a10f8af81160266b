//! Writers that observe a run: HDF5 run files, XDMF for ParaView, progress on stderr.

pub mod hdf5;
pub mod progress;
pub mod xdmf;
