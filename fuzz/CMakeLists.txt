# libFuzzer targets (clang only: the `fuzz` preset). Each feeds arbitrary bytes to one of
# drumix's readers of user files; scripts/fuzz.sh runs them all. An input is fine if the reader
# accepts it or throws drumix::Error (exit 2 for the user); anything else (a crash, a sanitizer
# report, another exception, a hang) is a bug.
foreach(target study_loader job_loader drum_loader scene_loader particle_csv particle_dump checkpoint_reader)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE drumix_build_flags)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_study_loader PRIVATE drumix_study)
target_link_libraries(fuzz_job_loader PRIVATE drumix_study)
target_link_libraries(fuzz_drum_loader PRIVATE drumix_study)
target_link_libraries(fuzz_scene_loader PRIVATE drumix_job)
target_link_libraries(fuzz_particle_csv PRIVATE drumix_mixing)
target_link_libraries(fuzz_particle_dump PRIVATE drumix_mixing)
target_link_libraries(fuzz_checkpoint_reader PRIVATE drumix_store)
