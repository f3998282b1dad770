test { duration = "2h", expect = "pass", expect_checks = { failed = 0 } }
-- Commands: every cmd.* call, the handle it returns, and what the session did with it.
cmd.pivot_schedule("off")   -- keep the ground loop's pairs out of the pivot's way
wait(120)

local c = assert(cmd.pivot_step{deg = 0.05, why = "api test"})
check(c.kind == "pivot_step" and c.source == "procedure" and c.origin == "api_commands" and c.why == "api test",
      "a command is tagged with its source and origin (%s)", tostring(c))
check(c:wait(60) == "executed" and math.abs(c.deg - 0.05) < 1e-9, "pivot_step executed: %+.3f deg", c.deg)
wait(30)

local p = assert(cmd.pivot_pair{rate_deg_s = -0.0025, tau_s = 10})
check(not p.closed_loop and p:wait(60) == "executed" and math.abs(p.rate_deg_s + 0.0025) < 1e-12,
      "an open-loop pivot pair keeps its rate (%+.4f deg/s)", p.rate_deg_s)
wait(scenario.half_nutation_s + 30)   -- both pulses done

local q = assert(cmd.pivot_pair{at = now() + 60})
check(q.closed_loop and q.state == "planned" and q.t_tag == now() + 60, "a closed-loop pair is planned at its tag")
local state = q:wait()
check(state == "executed" and q.final ~= nil and q.planned ~= nil,
      "closed-loop pair: planned %+.5f deg/s, final %+.5f deg/s (from the estimated roll)", q.planned or 0, q.final or 0)
wait(scenario.half_nutation_s + 30)

check(status.torquer_auto(), "the torquer is automatic at the start")
local t = assert(cmd.torquer{polarity = 1, why = "api test"})
check(not status.torquer_auto(), "forcing a polarity takes the torquer out of the automatic logic")
check(t:wait(10) == "executed" and status.torquer_polarity() == 1, "torquer +1 executed")
assert(cmd.torquer{polarity = 0})
cmd.torquer_mode("auto")
check(status.torquer_auto(), "cmd.torquer_mode(\"auto\")")
cmd.torquer_mode("manual")
check(not status.torquer_auto(), "cmd.torquer_mode(\"manual\")")
cmd.torquer_mode("auto")

local b = assert(cmd.pitch_bias{deg = 0.01})
check(b:wait(10) == "executed" and math.abs(status.pitch_bias_deg() - 0.01) < 1e-12, "pitch bias +0.01 deg executed")
assert(cmd.pitch_bias{deg = 0})

check(status.pivot_schedule() == "off", "cmd.pivot_schedule(\"off\")")
cmd.pivot_schedule("auto")
check(status.pivot_schedule() == "auto", "cmd.pivot_schedule(\"auto\")")

hold("torquer")
check(held("torquer") and status.held("torquer") and not held("all"), "hold(\"torquer\")")
release("torquer")
check(not held("torquer"), "release(\"torquer\")")
hold("all")
check(held("all"), "hold(\"all\")")
release("all")
check(not held("pivot") and not held("pitch") and not held("torquer"), "release(\"all\")")
cmd.hold("pitch")
check(held("pitch"), "cmd.hold is hold")
cmd.release("pitch")

local ok, err = pcall(cmd.pivot_step, {degs = 0.1})
check(not ok and err:find("unknown argument 'degs'", 1, true), "a misspelt argument is an error: %s", tostring(err))
ok, err = pcall(cmd.torquer, {polarity = 0.5})
check(not ok and err:find("polarity must be", 1, true), "a fractional polarity is an error")
ok, err = pcall(cmd.pivot_pair, {rate_deg_s = 0.001, closed_loop = true})
check(not ok and err:find("not both", 1, true), "an open-loop rate and closed_loop exclude each other")
ok, err = pcall(hold, "yaw")
check(not ok and err:find("unknown axis 'yaw'", 1, true), "an unknown axis is an error")
