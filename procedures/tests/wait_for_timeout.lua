test { duration = "1h", expect = "fail", expect_checks = { passed = 0, failed = 1 }, expect_state = "finished",
       expect_events = { "FAIL pivot beyond 3 deg within 10 min" } }
-- wait_for times out (returns false); wait_check records that as a failed check.
local held = wait_check(function() return tlm("pivot_deg") > 3 end, 600, "pivot beyond 3 deg within 10 min")
log("wait_check returned %s at %s", tostring(held), fmt_time())
