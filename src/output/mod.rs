//! Writers that observe a run: HDF5 run files, XDMF for ParaView, PNG pictures, progress on stderr.

pub mod hdf5;
pub mod png;
pub mod progress;
pub mod read;
pub mod tracers;
pub mod xdmf;
