drumix_test(cli_tests
  SOURCES index_command_test.cpp simulate_command_test.cpp
  DEPENDS drumix_core nlohmann_json::nlohmann_json)
add_dependencies(cli_tests drumix)
