test { scenario = { extends = "koreasat_i2", faults = { { at = "50h", kind = "sensor_intrusion", body = "sun", duration = "2d" } } },
       procedure = "../sensor_intrusion.lua", duration = "4d", answers = { alarm_wait_s = 300000, fault_at_s = 180000, max_latency_s = 900 },
       expect = "pass", expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "→ procedure sensor_intrusion", "sun intrusion", "Earth sensor masked in the filter" } }
-- The Sun in the Earth sensor every night near the March equinox (the scenario's epoch):
-- the first night's intrusion raises the Earth-sensor alarm within 15 min of the Sun
-- entering the sensor, the procedure predicts that night's and the next nights' windows
-- from the ephemeris, masks them in the filter, and the pointing estimate is back within
-- tolerance once the window has passed.
