test { operator = "override_hold.txt", duration = "14h", expect = "pass", expect_state = "finished",
       expect_checks = { failed = 0 },
       expect_events = { "suspended: pivot held by the operator", "day 1: 21 pairs executed, 4 suspended" } }
-- Manual override: the plan's pivot pairs are suspended while the operator holds the pivot
-- axis and resume after the release; the operator's steps run; the record shows both
-- sources, and the procedure saw it happen.
local plan = require("plan")
cmd.pivot_schedule("off")
local p = plan.compute(now(), now() + 86400)
plan.schedule(p, 1)

local hold_seen, release_seen
watchdog(function()
  if held("pivot") and not hold_seen then hold_seen = now() end
  if hold_seen and not held("pivot") and not release_seen then release_seen = now() end
end, { name = "operator hold" })

plan.run(p, 1, 12 * 3600 + 1800)   -- through the hold and one pair after it
check(hold_seen == 10 * 3600 + 2 and release_seen == 12 * 3600 + 2,
      "the procedure saw the hold at %s and the release at %s", fmt_time(hold_seen or 0), fmt_time(release_seen or 0))

local before, during, after = 0, 0, 0
for _, c in ipairs(schedule.list{ kind = "pivot_pair", source = "plan", to = 12 * 3600 + 1800 }) do
  if c.t_tag < 10 * 3600 then
    before = before + (c.state == "executed" and 1 or 0)
  elseif c.t_tag < 12 * 3600 then
    during = during + ((c.state == "cancelled" and c.reason:find("suspended: pivot held by the operator", 1, true)) and 1 or 0)
  else
    after = after + (c.state == "executed" and 1 or 0)
  end
end
check(before == 20, "the 20 pairs before the hold executed (%d)", before)
check(during == 4, "the 4 pairs during the hold were suspended (%d)", during)
check(after == 1, "the pair after the release executed: automatic commanding resumed (%d)", after)

local steps = schedule.list{ kind = "pivot_step", source = "operator" }
check(#steps == 2 and steps[1].state == "executed" and steps[2].state == "executed"
      and math.abs(steps[1].deg + 0.1) < 1e-9 and math.abs(steps[2].deg - 0.05) < 1e-9,
      "the operator's two pivot steps executed during the hold (%d)", #steps)
check(#schedule.list{ kind = "pivot_pair", source = "plan", state = "executed" } == 21, "plan commands and operator commands in one record")
check(math.abs(tlm.mean("roll_est_err_deg", 600)) < scenario.tolerances.roll_max_deg,
      "the roll is back within tolerance after the release (%+.3f deg)", tlm.mean("roll_est_err_deg", 600))
