drumix_test(cli_tests
  SOURCES index_command_test.cpp simulate_command_test.cpp study_command_test.cpp
  DEPENDS drumix_core drumix_store nlohmann_json::nlohmann_json SQLite::SQLite3)
add_dependencies(cli_tests drumix)
