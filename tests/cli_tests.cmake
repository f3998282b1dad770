# The command line end to end: exit codes, messages, the run folder, replay determinism.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS cli TIMEOUT 300)

# The session journal: the operator's log, queries, and a kill -9 in the middle of a run.
add_test(NAME journal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/journal_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(journal PROPERTIES LABELS cli TIMEOUT 300)

# Rewind and branch from the command line: a branch's telemetry up to the branch time is its
# parent's; bad --at values and non-journal folders refused (issue 11).
add_test(NAME rewind COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/rewind_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(rewind PROPERTIES LABELS cli TIMEOUT 300)

# The installed tree is relocatable and finds its procedures next to the executable.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.sh ${CMAKE_COMMAND}
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install PROPERTIES LABELS cli TIMEOUT 300)

# An OEM written by `tiltops ephemeris --format oem` is the orbit of another run (issue 13).
add_test(NAME oem COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/oem_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(oem PROPERTIES LABELS cli TIMEOUT 300)

# A run on the secular orbit follows the forecast's inclination; the plan names its orbit knowledge (issue 13).
add_test(NAME secular COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/secular_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(secular PROPERTIES LABELS cli TIMEOUT 600)
# Faults scheduled in a scenario, headless (issue 11): effects in telemetry, the instructor's record only.
add_test(NAME faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(faults PROPERTIES LABELS cli TIMEOUT 300)

# Issue 29: `tiltops debrief RUN_DIR` on a drill's run folder; hostile folders exit 2.
add_test(NAME debrief COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/debrief_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(debrief PROPERTIES LABELS "cli;debrief" TIMEOUT 120)

# Issue 26: a FIFO, a directory, /dev/zero, an over-size file and a NUL byte through every
# entry point that reads a file; output folders that are inputs; run ids that are paths.
add_test(NAME hostile_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_files_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(hostile_files PROPERTIES LABELS cli TIMEOUT 600)

# Numbers and orbits from every route (issue 26): hostile numbers of every CLI option, an
# operator file and a scenario file refused with the field named; tables beyond the row
# limit refused before a row; every orbit route refuses the orbits the scenario block refuses.
add_test(NAME hostile_numbers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_numbers_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(hostile_numbers PROPERTIES LABELS cli TIMEOUT 600)

# SIGTERM/SIGINT end every kind of long work within a second with the interrupted verdict;
# hostile Lua (finalizers, sub-frame waits, command floods) ends by itself (issue 26).
add_test(NAME signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/signals_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(signals PROPERTIES LABELS cli TIMEOUT 600)

# Issue 30: every table of docs/physics.md is what scripts/physics-tables.sh measures; the
# short ones are measured again here and compared (a difference fails, with the diff).
add_test(NAME physics_tables COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/physics_tables_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(physics_tables PROPERTIES LABELS cli TIMEOUT 300)

# Issue 29: a recovery procedure started from an operator file beside the daily plan holds
# the pivot (the plan's pairs suspended, then resumed), passes, and replays; truthful outcomes.
add_test(NAME live_procedures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/live_procedures_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(live_procedures PROPERTIES LABELS cli TIMEOUT 120)

# The floor plan (docs/design.md): no room includes one above it, every folder of C++ is a
# room with its tests in tests/<room>/, and the design's table is the one the includes draw.
add_test(NAME floor_plan COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/floor-plan.py --check)
set_tests_properties(floor_plan PROPERTIES LABELS cli TIMEOUT 60)

# Docs that cannot drift (issue 30): docs/procedures.md, scenarios.md, commands.md are
# `tiltops help TOPIC --markdown` now (scripts/gen-docs.sh regenerates them).
add_test(NAME docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs PROPERTIES LABELS cli TIMEOUT 120)

# Issue 29: stations. `tiltops serve` and three `tiltops attach` stations in tmux (skipped
# without tmux); the second-user checks run as root only.
add_test(NAME stations COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/stations_test.sh $<TARGET_FILE:tiltops> ${PROJECT_SOURCE_DIR})
set_tests_properties(stations PROPERTIES LABELS "cli;station;e2e" TIMEOUT 120 RESOURCE_LOCK tmux)
