drumix_module(cli
  SOURCES calibrate_command.cpp index_command.cpp option_parsing.cpp simulate_command.cpp study_commands.cpp
  DEPENDS drumix_core drumix_mixing drumix_study drumix_job drumix_sched drumix_store drumix_report CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)

add_executable(drumix main.cpp)
target_link_libraries(drumix PRIVATE drumix_cli drumix_build_flags)
set_target_properties(drumix PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
