test { procedure = "../pivot_trim.lua", duration = "2h", answers = { trim_deg = 0.3 }, expect = "pass",
       expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "confirm trim: pivot pair of +0.300 deg", "ground loop schedules the pivot pairs" } }
-- A manual trim of +0.3 deg: the roll moves by about -0.3 deg (Eq. 27), the automatic pivot
-- schedule is restored.
