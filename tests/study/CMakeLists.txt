drumix_test(study_tests SOURCES scene_spec_test.cpp design_expansion_test.cpp job_id_test.cpp paper_study_test.cpp DEPENDS drumix_study)
