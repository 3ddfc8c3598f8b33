# Files of a study: HDF5 snapshots (+ XDMF for ParaView), HDF5 checkpoints, the SQLite results
# database. Knows the engine's state struct; knows nothing of MPI.
drumix_module(store
  SOURCES snapshot_series.cpp results_database.cpp checkpoint_file.cpp hdf5_support.cpp
  DEPENDS drumix_core drumix_dem fmt::fmt HDF5::HDF5 SQLite::SQLite3)
