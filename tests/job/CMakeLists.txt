drumix_test(job_tests SOURCES drum_job_spec_test.cpp drum_fill_test.cpp drum_settle_test.cpp
            drum_sink_test.cpp fill_measure_test.cpp golden_contact_test.cpp scene_spec_test.cpp
            DEPENDS drumix_job)
# The long drum runs: the sanitized build (DRUMIX_LONG_TESTS off) does not run them, so it does
# not build them either.
if(DRUMIX_LONG_TESTS)
  drumix_test(job_physics_tests SOURCES drum_physics_test.cpp DEPENDS drumix_job LABELS physics)
  # The poured beds of every set-up: the scaled study's drum in the physics label, the study's own
  # full-size drum (~15 minutes of CPU) in physics_full, which CI leaves out.
  drumix_test(poured_bed_tests SOURCES poured_bed_test.cpp DEPENDS drumix_job LABELS physics)
  drumix_test(poured_bed_full_tests SOURCES poured_bed_test.cpp DEPENDS drumix_job LABELS physics_full)
  target_compile_definitions(poured_bed_full_tests PRIVATE DRUMIX_FULL_SIZE_BEDS)
endif()
