# The coordinator/worker protocol, and the executors driven by fake job runners (no DEM run).
drumix_test(sched_tests SOURCES protocol_test.cpp executor_test.cpp DEPENDS drumix_sched)
