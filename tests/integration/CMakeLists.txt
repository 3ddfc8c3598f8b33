# Whole studies through the drumix binary (real drum jobs; about a minute in Release).
drumix_test(integration_tests SOURCES demo_study_test.cpp DEPENDS drumix_store LABELS integration)
add_dependencies(integration_tests drumix)
