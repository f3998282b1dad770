test { scenario = { extends = "koreasat_i2", faults = { { at = "6h", kind = "torquer_failed_off" } } },
       procedure = "../torquer_anomaly.lua", duration = "1d",
       answers = { alarm_wait_s = 30000, recover_timeout_s = 3600 },
       expect = "fail", expect_state = "finished", expect_checks = { failed = 1 },
       expect_events = { "torquer anomaly: off", "test 4: -1 failed",
                         "FAIL torquer answers again within 01:00:00: it did not in 4 tests; failed off (no torque: the yaw is not controlled); left manual and off" } }
-- The coil fails off for good: every test fails, and after recover_timeout_s the procedure
-- leaves the torquer manual and commanded off and fails its check, saying which fault the
-- flag shows. The run's verdict is "fail" (exit 1): nothing recovered the yaw control.
