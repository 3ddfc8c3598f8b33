# Files of a study: HDF5 snapshots (+ XDMF for ParaView), HDF5 checkpoints, the SQLite results
# database. Knows the engine's state struct; knows nothing of MPI. SQLite is private: the
# database's users ask it typed questions (store/results_database.h) and write no SQL.
drumix_module(store
  SOURCES snapshot_series.cpp checkpoint_file.cpp hdf5_support.cpp sqlite_connection.cpp
          results_schema.cpp results_database.cpp study_records.cpp job_records.cpp
          run_records.cpp sample_records.cpp block_records.cpp
  DEPENDS drumix_core drumix_dem fmt::fmt HDF5::HDF5
  PRIVATE_DEPENDS SQLite::SQLite3)
