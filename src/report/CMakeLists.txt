# The study's answers: sensitivity tables, factor effects, time to mix, plots.
drumix_module(report
  SOURCES replicate_stats.cpp spread_interval.cpp averaging_window.cpp published_comparison.cpp
          block_figures.cpp study_report.cpp
  DEPENDS drumix_core drumix_store drumix_plot fmt::fmt nlohmann_json::nlohmann_json Boost::headers)

# GCC 12 reports a false -Wrestrict inside libstdc++'s string concatenation (GCC bug 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(study_report.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
