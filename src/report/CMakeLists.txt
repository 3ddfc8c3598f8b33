# The study's answers: sensitivity tables, factor effects, time to mix, plots. It asks the store
# typed questions and writes no SQL: SQLite is not among its dependencies.
drumix_module(report
  SOURCES replicate_stats.cpp spread_interval.cpp averaging_window.cpp published_comparison.cpp
          block_figures.cpp report_table.cpp study_results.cpp study_tables.cpp study_figures.cpp
          study_comparison.cpp study_report.cpp
  DEPENDS drumix_core drumix_store drumix_plot fmt::fmt nlohmann_json::nlohmann_json Boost::headers)

# GCC 12 reports a false -Wrestrict inside libstdc++'s string concatenation (GCC bug 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(report_table.cpp study_results.cpp study_tables.cpp study_figures.cpp
                              study_comparison.cpp study_report.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
