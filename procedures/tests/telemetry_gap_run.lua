test { scenario = { extends = "koreasat_i2", faults = { { at = "50h", kind = "telemetry_gap", duration = "1h" } } },
       procedure = "../telemetry_gap.lua", duration = "3d", answers = { alarm_wait_s = 190000, fault_at_s = 180000, max_latency_s = 30 },
       expect = "pass", expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "→ procedure telemetry_gap", "hold pivot", "hold torquer", "telemetry back at",
                         "filter re-converged", "release pivot", "release torquer" } }
-- A one-hour telemetry gap after the run has settled: the tlm_age alarm within 30 s (three
-- telemetry periods, checked at the next 16-s torquer cycle), commanding held while the
-- ground is blind, the filter re-converged on the frames that come back, and the pointing
-- estimate back within the scenario's tolerances (the procedure's own checks).
