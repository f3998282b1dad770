test { duration = "1h", operator_lines = "00:00:30 proc pause\n00:05:00 proc step\n00:10:00 proc step\n00:15:00 proc resume\n",
       expect = "pass", expect_checks = { failed = 0 } }
-- proc step runs to the next step() or wait and pauses again (SPELL's STEP mode).
local times = {}
step("one", function() wait(60) end)
times[1] = now()
step("two", function() wait(60) end)
times[2] = now()
step("three", function() end)
times[3] = now()
check(times[1] == 300 and times[2] == 900 and times[3] == 900,
      "stepped through: %.0f, %.0f, %.0f s (300, 900, 900)", times[1], times[2], times[3])
