test { duration = "1h", expect = "pass", expect_checks = { failed = 0 },
       expect_events = { "pivot_step rejected: pivot step +9.000 deg", "pivot_step rejected: pivot would reach" } }
-- Out-of-limit commands are rejected with the reason, logged, and the procedure is told:
-- at once (nil, message, handle) or when sent (handle:wait() -> "rejected", reason).
cmd.pivot_schedule("off")
local c, err, h = cmd.pivot_step{deg = 9}
check(c == nil and err:find("rejected", 1, true) and h.state == "rejected" and h.reason ~= "",
      "an out-of-range step is rejected at once: %s", tostring(err))
local a = assert(cmd.pivot_step{deg = 3})
check(a:wait(60) == "executed", "a 3-deg step runs")
wait(60)
local b = assert(cmd.pivot_step{deg = 3})   -- would take the pivot to 6 deg
local state, reason = b:wait(60)
check(state == "rejected" and reason:find("beyond its limit", 1, true), "rejected when sent: %s", reason)
check(math.abs(tlm("pivot_deg") - 3) < 0.05, "the pivot stayed where it was (%.3f deg)", tlm("pivot_deg"))
