# scripts/slurm/drumix.sbatch on a real single-node Slurm started by the test
# (scripts/slurm/local-cluster.sh; needs root and Debian's slurm-wlm and munge, which
# scripts/setup.sh installs): sbatch, SIGTERM before the time limit, requeue, resume. About 40 s.
add_test(NAME slurm_cluster_requeue
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:drumix>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cluster_requeue PROPERTIES LABELS integration SKIP_RETURN_CODE 77
                                                      TIMEOUT 600 RESOURCE_LOCK local_slurm
                                                      COST 74)

# Two throwaway clusters on one host would share its node name and munged: one at a time
# (RESOURCE_LOCK).
# drumix run --launcher srun (scripts/slurm/drumix-srun.sbatch): each job a step of one
# allocation; the allocation cancelled mid-job, then resumed by a second submission. About 60 s.
add_test(NAME slurm_srun_launcher_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/srun_launcher_test.sh $<TARGET_FILE:drumix>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_srun_launcher_resume PROPERTIES LABELS integration SKIP_RETURN_CODE 77
                                                           TIMEOUT 600 RESOURCE_LOCK local_slurm
                                                           COST 48)
