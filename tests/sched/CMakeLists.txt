# The coordinator/worker protocol, the executors driven by fake job runners (no DEM run), and a
# study's registration in its database.
drumix_test(sched_tests SOURCES protocol_test.cpp thread_grant_test.cpp executor_test.cpp coordinator_test.cpp slurm_allocation_test.cpp study_database_test.cpp study_lock_test.cpp
            DEPENDS drumix_sched)
# The MPI executor through the same fake runners: each test runs itself again under mpirun.
drumix_test(mpi_executor_tests SOURCES mpi_executor_test.cpp DEPENDS drumix_sched)
