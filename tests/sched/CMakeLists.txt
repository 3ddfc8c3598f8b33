# The coordinator/worker protocol, the executors driven by fake job runners (no DEM run), and a
# study's registration in its database.
drumix_test(sched_tests SOURCES protocol_test.cpp thread_grant_test.cpp executor_test.cpp study_database_test.cpp study_lock_test.cpp
            DEPENDS drumix_sched)
