test { scenario = { extends = "koreasat_i2", faults = { { at = "6h", kind = "torquer_failed_off", duration = "1h" } } },
       procedure = "../torquer_anomaly.lua", duration = "2d",
       answers = { alarm_wait_s = 30000, fault_at_s = 21600, max_latency_s = 60 },
       expect = "pass", expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "→ procedure torquer_anomaly", "torquer anomaly: off", "test 1: +1 failed",
                         "torquer auto" } }
-- The torquer's coil fails off for an hour during the yaw acquisition (the ground loop is
-- switching it then): the current flag stays 0 while the torquer is commanded on, the
-- disagreement is alarmed within a minute, the tests fail while it is off and one passes once
-- it answers again; the ground loop takes it back and brings the yaw within its tolerance.
