test { scenario = { extends = "koreasat_i2", faults = { { at = "50h", kind = "earth_sensor_dropout", duration = "1h" } } },
       procedure = "../telemetry_gap.lua", duration = "3d", answers = { alarm_wait_s = 190000, fault_at_s = 180000, max_latency_s = 30 },
       expect = "pass", expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "→ procedure telemetry_gap", "Earth sensor: no roll or pitch", "hold pivot", "hold torquer",
                         "telemetry back at", "filter re-converged", "release pivot", "release torquer" } }
-- A one-hour Earth-sensor dropout after the run has settled (frames keep coming, without
-- roll and pitch): the earth_sensor_data alarm within 30 s (three telemetry periods),
-- automatic commanding held while the filter has the wheel speed only, released once the
-- filter has re-converged on the Earth sensor, and the pointing back within tolerances.
