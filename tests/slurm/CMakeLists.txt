# A sharded run on a private single-node Slurm cluster (munged, slurmctld and slurmd started by
# the test in a temporary folder, on their own socket and ports): the merged database holds
# the runs of one process, bit for bit. Needs root and slurm-wlm, munge (make test installs
# them); skipped otherwise. One cluster at a time: RESOURCE_LOCK.
add_test(NAME slurm_shards
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_shards_test.sh
                 $<TARGET_FILE:koopinv> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_shards PROPERTIES
                     RESOURCE_LOCK slurm
                     TIMEOUT 600
                     SKIP_RETURN_CODE 77
                     LABELS slurm)
