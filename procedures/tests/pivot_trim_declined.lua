test { procedure = "../pivot_trim.lua", duration = "1h", answers = { trim = "no" }, expect = "pass",
       expect_state = "finished", expect_events = { "trim not confirmed: nothing commanded" } }
-- The operator says no: nothing is commanded.
