test { scenario = { extends = "koreasat_i2", faults = { { at = "50h", kind = "pivot_stuck", duration = "2h" } } },
       procedure = "../pivot_anomaly.lua", duration = "3d", answers = { alarm_wait_s = 190000, fault_at_s = 180000, max_latency_s = 600 },
       expect = "pass", expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "→ procedure pivot_anomaly", "ground loop pivot schedule off", "failed",
                         "expected pivot realigned", "ground loop schedules the pivot pairs" } }
-- The pivot stuck for two hours after the run has settled: the ground loop's next pair does
-- not move it, the disagreement (or the pair's failed verification) raises the alarm within
-- 10 min, the test pairs fail while it is stuck and one is verified once it moves again,
-- the expected pivot is realigned and the closed-loop pairs bring the roll back within its
-- tolerance.
