# Runs a study: one coordinator loop (the one database writer) over launchers: local worker
# processes, srun steps, MPI ranks.
drumix_module(sched
  SOURCES study_database.cpp job_checkpoint.cpp protocol.cpp worker.cpp worker_exit.cpp stop_signal.cpp study_lock.cpp study_book.cpp thread_grant.cpp usable_cores.cpp coordinator.cpp process_launcher.cpp worker_command.cpp slurm_allocation.cpp local_executor.cpp mpi_executor.cpp srun_executor.cpp
  DEPENDS drumix_core drumix_study drumix_store drumix_job fmt::fmt MPI::MPI_CXX)
