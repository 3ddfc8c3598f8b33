# Benchmarks: separate executables, outside the test run. Each prints its figures and the
# process's peak resident memory.
add_library(drumix_bench_support INTERFACE)
target_include_directories(drumix_bench_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(mixing_bench mixing_bench.cpp)
target_link_libraries(mixing_bench PRIVATE drumix_mixing drumix_bench_support benchmark::benchmark
                                           drumix_build_flags)

add_executable(engine_drum_bench engine_drum_bench.cpp)
target_link_libraries(engine_drum_bench PRIVATE drumix_dem drumix_geometry drumix_mixing drumix_bench_support
                                                drumix_build_flags)

# The whole drum-job protocol (fill, settle, rotation) as `drumix simulate` runs it, timed per phase
# (bench/drum_protocol_vs_liggghts.sh).
add_executable(drum_protocol_bench drum_protocol_bench.cpp)
target_link_libraries(drum_protocol_bench PRIVATE drumix_job drumix_bench_support fmt::fmt
                                                  drumix_build_flags)

# What checkpoints cost a drum job (write and read time, size, share of the run at the default
# cadence): bench/jobs/full_bi_C.json is the study's largest bed.
add_executable(checkpoint_bench checkpoint_bench.cpp)
target_link_libraries(checkpoint_bench PRIVATE drumix_job drumix_store drumix_bench_support fmt::fmt
                                               drumix_build_flags)

# The poured fill of the study's full-size bi-disperse bed, in CPU seconds (bench/jobs/full_bi_fill.json).
add_executable(poured_fill_bench poured_fill_bench.cpp)
target_link_libraries(poured_fill_bench PRIVATE drumix_job drumix_bench_support fmt::fmt
                                                drumix_build_flags)

# One job's rotation on 1, 2, ... threads from the same settled state: rate, speed-up,
# efficiency and a hash of the final state (bench/thread_scaling.sh).
add_executable(thread_scaling_bench thread_scaling_bench.cpp)
target_link_libraries(thread_scaling_bench PRIVATE drumix_job drumix_bench_support fmt::fmt
                                                   drumix_build_flags)
