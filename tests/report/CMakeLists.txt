# The study report's statistics, its tables and figures by design block and its comparison with
# published findings.
drumix_test(report_tests
  SOURCES replicate_stats_test.cpp block_report_test.cpp spread_interval_test.cpp
          averaging_window_test.cpp comparison_report_test.cpp block_figures_test.cpp
  DEPENDS drumix_report drumix_store fmt::fmt nlohmann_json::nlohmann_json)
