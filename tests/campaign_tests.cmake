# Campaigns end to end: the command line (refusals, resume, timeout, crash, report) and the
# Slurm backend on a one-node Slurm cluster started by the test (needs root and slurm-wlm).
add_test(NAME campaign_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_cli PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME slurm_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_campaign_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_campaign PROPERTIES LABELS "cli;slurm" TIMEOUT 300 RUN_SERIAL TRUE)
# Issue 26: hostile names and paths through gnuplot and Slurm, campaign state read back.
add_test(NAME campaign_hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign_hostile_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_hostile PROPERTIES LABELS cli TIMEOUT 300)
