drumix_test(study_tests SOURCES scene_spec_test.cpp DEPENDS drumix_study)
