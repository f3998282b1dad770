# Procedure tests and end-to-end `tiltops run` / `tiltops check` tests (owned by scripting/).
# Included from tests/CMakeLists.txt:  include(${CMAKE_CURRENT_SOURCE_DIR}/procedure_tests.cmake)
#
# `procedures`: every procedures/tests/*.lua, one line each and "N passed, N failed", with a
# JUnit report in the build folder. The others drive the executable as a user does and check
# its exit codes (0 every check passed, 1 a check failed, 2 bad input or a procedure error).

set(_tiltops $<TARGET_FILE:tiltops>)
set(_procedures ${PROJECT_SOURCE_DIR}/procedures)
set(_e2e ${CMAKE_BINARY_DIR}/procedure-e2e)

add_test(NAME procedures
  COMMAND ${_tiltops} test ${PROJECT_SOURCE_DIR}/procedures/tests --junit ${CMAKE_BINARY_DIR}/procedure-tests.xml)
set_tests_properties(procedures PROPERTIES LABELS "procedures" TIMEOUT 300)

# The daily plan over 3 simulated days on the default scenario passes its own pointing checks.
add_test(NAME procedure_run_daily_plan_3d
  COMMAND ${_tiltops} run ${_procedures}/daily_plan.lua --duration 3d --quiet --out ${_e2e}/daily_plan_3d)
set_tests_properties(procedure_run_daily_plan_3d PROPERTIES LABELS "procedures" TIMEOUT 120)

# The same with the manual-override operator file: pairs suspended during the hold, by hand
# steps, and still every check passed.
add_test(NAME procedure_run_daily_plan_override
  COMMAND ${_tiltops} run ${_procedures}/daily_plan.lua --duration 1d --quiet
          --operator ${_procedures}/tests/override_hold.txt --out ${_e2e}/daily_plan_override)
set_tests_properties(procedure_run_daily_plan_override PROPERTIES LABELS "procedures" TIMEOUT 120)

# Determinism: the same procedure, scenario, seed and operator file give byte-identical telemetry.
add_test(NAME procedure_run_deterministic
  COMMAND sh -c "\"$1\" run \"$2/daily_plan.lua\" --duration 1d --seed 7 --operator \"$2/tests/override_hold.txt\" --quiet --out \"$3/a\" && \"$1\" run \"$2/daily_plan.lua\" --duration 1d --seed 7 --operator \"$2/tests/override_hold.txt\" --quiet --out \"$3/b\" && cmp \"$3/a/telemetry.csv\" \"$3/b/telemetry.csv\" && cmp \"$3/a/commands.csv\" \"$3/b/commands.csv\""
          sh ${_tiltops} ${_procedures} ${_e2e}/deterministic)
set_tests_properties(procedure_run_deterministic PROPERTIES LABELS "procedures" TIMEOUT 120)

# Exit codes: a failed check is 1, a procedure error 2, bad input 2.
add_test(NAME procedure_run_exit_1_on_failed_check
  COMMAND sh -c "\"$1\" run \"$2\" --duration 10m --quiet --out \"$3\"; test $? -eq 1"
          sh ${_tiltops} ${_procedures}/tests/check_fails.lua ${_e2e}/exit_1)
add_test(NAME procedure_run_exit_2_on_procedure_error
  COMMAND sh -c "\"$1\" run \"$2\" --duration 10m --quiet --out \"$3\"; test $? -eq 2"
          sh ${_tiltops} ${_procedures}/tests/runtime_error.lua ${_e2e}/exit_2)
add_test(NAME procedure_run_exit_2_on_bad_input
  COMMAND sh -c "\"$1\" run \"$2\" --scenario no_such_scenario --quiet; test $? -eq 2"
          sh ${_tiltops} ${_procedures}/daily_plan.lua)
set_tests_properties(procedure_run_exit_1_on_failed_check procedure_run_exit_2_on_procedure_error
  procedure_run_exit_2_on_bad_input PROPERTIES LABELS "procedures" TIMEOUT 60)

# `tiltops check`: the shipped procedures are clean; an out-of-limit command is found
# without running.
add_test(NAME procedure_check_shipped
  COMMAND ${_tiltops} check ${_procedures}/daily_plan.lua ${_procedures}/yaw_acquisition.lua ${_procedures}/pivot_trim.lua
          ${_procedures}/telemetry_gap.lua ${_procedures}/pivot_anomaly.lua ${_procedures}/sensor_intrusion.lua
          ${_procedures}/torquer_anomaly.lua)
add_test(NAME procedure_check_finds_out_of_limit
  COMMAND ${_tiltops} check ${_procedures}/tests/out_of_limit_command.lua)
set_tests_properties(procedure_check_finds_out_of_limit PROPERTIES WILL_FAIL TRUE)
set_tests_properties(procedure_check_shipped procedure_check_finds_out_of_limit PROPERTIES LABELS "procedures" TIMEOUT 60)

unset(_tiltops)
unset(_procedures)
unset(_e2e)
