# The committed results databases reproduce their committed reports (results/README.md).
add_test(NAME committed_results
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/committed_results.sh $<TARGET_FILE:drumix>
                 ${PROJECT_SOURCE_DIR}/results)
set_tests_properties(committed_results PROPERTIES COST 5)
