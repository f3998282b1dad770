test { duration = "2h", expect = "pass", expect_checks = { passed = 4, failed = 0 } }
-- Preconditions (PLUTO): a value, a function, a function given time to hold.
precondition("a true value", true)
precondition("a function that holds", function() return tlm("pitch_sigma_deg") < 1 end)
precondition("a condition to wait for", function() return now() >= 60 end, 600)
check(now() == 60, "the awaited precondition held at t = %.0f", now())
