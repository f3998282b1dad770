test { duration = "1h", operator_lines = "00:10:00 hold torquer\n00:15:00 note looking\n00:20:00 release torquer\n",
       expect = "pass", expect_checks = { failed = 0 } }
-- What the procedure sees of the session, operator actions included.
check(status.torquer_auto() and status.pivot_schedule() == "auto", "the ground loop's defaults")
check(type(status.pivot_projected_deg()) == "number" and status.torquer_polarity() == 0, "pivot and torquer state")
check(status.procedure().name == "api_status" and status.procedure().state == "running", "status.procedure()")
check(type(status.alarms()) == "table", "status.alarms()")
local saw = wait_for(function() return held("torquer") end, 3600, "operator holds the torquer")
-- The operator's line runs at 00:10:00 after that frame; predicates see it at the next one.
check(saw and now() == 602, "the procedure sees the operator's hold at the next frame (t = %.0f)", now())
wait_until(1300)
local lines = {}
for _, input in ipairs(status.operator_inputs()) do lines[#lines + 1] = input.line end
check(table.concat(lines, "|") == "hold torquer|note looking|release torquer", "status.operator_inputs(): %s",
      table.concat(lines, "|"))
check(#status.operator_inputs(1000) == 1, "status.operator_inputs(since)")
