-- Recovery from a torquer anomaly: the torquer_disagree alarm (the coil-current flag differs
-- from the commanded polarity for longer than its limit) and a torquer command that failed
-- its verification both name this procedure. A coil or driver that failed off, a driver
-- stuck on and commands that never reached the spacecraft look alike from the ground: the
-- flag does not follow the commands. So:
--   1. take the torquer from the ground loop (manual) and command it off: a coil stuck on
--      keeps turning the momentum, and the operator must see at once whether it stops;
--   2. test it every retest_s: one polarity for test_s, then off, each command verified by
--      the current flag (the polarity alternates from test to test, so the tests leave the
--      yaw where it was: a minute of torque moves it by a few thousandths of a degree);
--   3. when a test verifies both commands (the torquer answers again): hand it back to the
--      ground loop and check that the yaw comes back within the scenario's tolerance;
--      when it does not answer within recover_timeout_s: leave it manual and commanded off,
--      say what the flag showed (failed off, or stuck at a polarity) and fail the check: the
--      yaw is not controlled until engineering switches to the redundant coil.
--
-- Parameters (--answer NAME=VALUE): alarm_wait_s = 86400, test_s = 60, retest_s = 900,
-- recover_timeout_s = 21600, settle_s = 86400 (the yaw judged within this long after the
-- hand-back; the ground loop's torquer moves it by about 0.1 deg an hour).
-- Rehearsal grading: fault_at_s and max_latency_s = 60 check how long the detection took.
local recovery = require("recovery")
local test_s = param("test_s", 60)
local retest_s = param("retest_s", 900)
local recover_timeout_s = param("recover_timeout_s", 6 * 3600)
local settle_s = param("settle_s", 86400)
local period = scenario.telemetry_period_s

local alarm = recovery.wait_for_alarm("torquer_disagree", "torquer_anomaly", "torquer", "torquer", 86400)
log("torquer anomaly: %s (raised %s); commanded %+d, current flag %+d", alarm.text, fmt_time(alarm.t_s),
    status.torquer_polarity(), tlm("torquer"))
recovery.grade_latency(alarm, "torquer", 60)

-- A command and the verdict of its current-flag verification: "verified", "failed", or the
-- state it ended in when it never executed.
local function command_torquer(polarity, why)
  local c = assert(cmd.torquer{polarity = polarity, why = why})
  local state = c:wait(600)
  if state ~= "executed" then return state end
  wait_for(function() return c.verification ~= "pending" end, 10 * period, "torquer verification")
  return c.verification, c.verification_reason
end

step("Take the torquer and command it off", function()
  cmd.torquer_mode("manual")
  local verdict, why = command_torquer(0, "torquer anomaly: off")
  log("torquer off: %s (%s); current flag %+d", verdict, why or "", tlm("torquer"))
end)

local attempts, answered = 0, false
step("Test the torquer", function()
  local deadline = now() + recover_timeout_s
  while true do
    attempts = attempts + 1
    local p = attempts % 2 == 1 and 1 or -1
    local on, on_why = command_torquer(p, string.format("torquer anomaly test %d: on", attempts))
    wait(test_s)
    local off, off_why = command_torquer(0, string.format("torquer anomaly test %d: off", attempts))
    log("test %d: %+d %s (%s); 0 %s (%s)", attempts, p, on, on_why or "", off, off_why or "")
    if on == "verified" and off == "verified" then
      answered = true
      return
    end
    if now() + retest_s >= deadline then return end
    wait(retest_s)
  end
end)

if not answered then
  -- Left as it is safest: manual, commanded off. What the flag shows says which fault.
  local flag = tlm("torquer")
  local what = flag ~= 0 and string.format("stuck on at %+d (the yaw is driven: engineering now)", flag)
      or "failed off (no torque: the yaw is not controlled)"
  check(false, "torquer answers again within %s: it did not in %d tests; %s; left manual and off",
        fmt_time(recover_timeout_s), attempts, what)
  return
end

step("Hand the torquer back to the ground loop", function()
  cmd.torquer_mode("auto")
  axis.release("torquer")  -- the plan's and the ground loop's torquer commands resume
end)

step("Yaw within tolerance", function()
  recovery.check_back("torquer_disagree", "yaw_est_err_deg", scenario.tolerances.yaw_max_deg, settle_s, "yaw",
                      "torquer", "hand-back")
end)
