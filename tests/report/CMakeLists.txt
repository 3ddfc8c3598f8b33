# The study report's statistics and its tables by design block.
drumix_test(report_tests
  SOURCES replicate_stats_test.cpp block_report_test.cpp spread_interval_test.cpp
          averaging_window_test.cpp
  DEPENDS drumix_report drumix_store)
