# The JSON schemas under schemas/ are compiled into the program, so validation needs no files
# beside the binary and always matches the code that reads the documents.
set(schema_sources "")
foreach(schema scene job drum material study packing)
  file(READ ${PROJECT_SOURCE_DIR}/schemas/${schema}.schema.json DRUMIX_SCHEMA_TEXT)
  set(DRUMIX_SCHEMA_NAME ${schema})
  configure_file(embedded_schema.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/${schema}_schema.cpp @ONLY)
  list(APPEND schema_sources ${CMAKE_CURRENT_BINARY_DIR}/${schema}_schema.cpp)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/schemas/${schema}.schema.json)
endforeach()

drumix_module(study
  SOURCES json_document.cpp scene_spec.cpp design_expansion.cpp job_id.cpp drum_job.cpp library_folders.cpp packing_table.cpp safe_name.cpp study_spec.cpp published_findings.cpp makespan.cpp core_sharing.cpp rate_estimate.cpp ${schema_sources}
  DEPENDS drumix_core drumix_contact nlohmann_json::nlohmann_json valijson fmt::fmt
          OpenSSL::Crypto)

# GCC 12 reports a false -Wrestrict inside libstdc++'s string copy as instantiated by valijson
# (GCC bug 105651); the warning stays on for everything else.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(json_document.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()
