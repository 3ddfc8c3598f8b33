# Every drumix command README.md and docs/ show, run on the demo study (about a minute).
add_test(NAME doc_commands
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:drumix>)
set_tests_properties(doc_commands PROPERTIES LABELS integration TIMEOUT 1800 COST 12)
