# The core module's files written whole and their errors.
drumix_test(core_tests SOURCES safe_file_test.cpp DEPENDS drumix_core)
