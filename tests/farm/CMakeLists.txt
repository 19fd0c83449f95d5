# Render-farm recipes of docs/cli.md run for real: the Slurm array job on a
# one-node cluster that the script starts and stops. Exit 77 (a loud skip)
# only where Slurm, munge or the rights to start their daemons are missing.
add_test(NAME farm.slurm_array_job
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:raytrace> ${PROJECT_SOURCE_DIR})
# The script's own limits (30 s for the daemons, 600 s for the jobs) end it
# first, so its trap always stops the daemons.
set_tests_properties(farm.slurm_array_job PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
