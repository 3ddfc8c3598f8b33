# Whole studies through the drumix binary (real drum jobs, kills, resumes, mpirun; a few minutes
# in Release).
drumix_test(integration_tests SOURCES demo_study_test.cpp resume_test.cpp slurm_script_test.cpp DEPENDS drumix_store LABELS integration)
add_dependencies(integration_tests drumix)
