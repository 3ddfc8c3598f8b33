drumix_test(job_tests SOURCES drum_job_spec_test.cpp drum_fill_test.cpp drum_sink_test.cpp
            DEPENDS drumix_job)
drumix_test(job_physics_tests SOURCES drum_physics_test.cpp DEPENDS drumix_job LABELS physics)
