# Replays every input the fuzzers found (fuzz/regressions/<target>/) and their seeds through the
# same readers, in the ordinary build: each must be read or refused with drumix::Error.
drumix_test(fuzz_replay_tests SOURCES fuzz_replay_test.cpp
            DEPENDS drumix_job drumix_mixing drumix_store)
