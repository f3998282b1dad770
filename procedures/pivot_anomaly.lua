-- Recovery from a pivot anomaly (issue 11): the pivot_disagree alarm (the telemetered pivot
-- is not where the commanded pulses put it) and a pivot command that failed its
-- verification both name this procedure. A stuck or drifting mechanism, or commands that
-- never reached the spacecraft, look the same from the ground: the pivot does not do what
-- it is told. So:
--   1. take the pivot (axis.claim, in recovery.wait_for_alarm: the daily plan's pairs beside
--      it are suspended) and the ground loop's automatic pairs off (pairs computed against a
--      pivot that does not move would pile up an error the moment it frees; a hold would
--      cancel the tests too);
--   2. measure the pivot's own drift over drift_window_s;
--   3. test it with a small nutation-free pair (Eq. 27-28: two pulses half a nutation
--      period apart) and wait for its verification; repeat every retest_s until one is
--      verified and the drift is within drift_ok_deg_s (the mechanism answers again);
--   4. realign the expected pivot on the telemetered one, restore the automatic pairs, give
--      the pivot back (the plan's pairs resume) and check that the roll comes back within the
--      scenario's tolerance.
-- Started beside the daily plan: `proc run pivot_anomaly` (console `:` line or --operator file).
--
-- Parameters (--answer NAME=VALUE): alarm_wait_s = 86400, test_deg = 0.02,
-- drift_window_s = 300, drift_ok_deg_s = 2e-5, retest_s = 900, recover_timeout_s = 43200,
-- settle_s = 7200 (pointing judged this long after the release).
-- Rehearsal grading: fault_at_s and max_latency_s = 600 check how long the detection took.
local recovery = require("recovery")
local test_deg = param("test_deg", 0.02)
local drift_window_s = param("drift_window_s", 300)
local drift_ok = param("drift_ok_deg_s", 2e-5)
local retest_s = param("retest_s", 900)
local recover_timeout_s = param("recover_timeout_s", 12 * 3600)
local settle_s = param("settle_s", 7200)

local alarm = recovery.wait_for_alarm("pivot_disagree", "pivot_anomaly", "pivot", "pivot", 86400)
log("pivot anomaly: %s (raised %s); expected pivot %+.4f deg, telemetered %+.4f deg", alarm.text, fmt_time(alarm.t_s),
    detection.expected_pivot_deg() or 0, tlm("pivot_deg"))
recovery.grade_latency(alarm, "pivot", 600)

local previous_schedule = status.pivot_schedule()
step("Suspend the automatic pivot pairs", function() cmd.pivot_schedule("off") end)

local tau = scenario.pivot.tau_s
local function drift_rate()
  local t0 = now() - drift_window_s
  return (tlm("pivot_deg") - tlm.at("pivot_deg", t0)) / drift_window_s
end

local attempts = 0
step("Test the pivot", function()
  local deadline = now() + recover_timeout_s
  while true do
    wait(drift_window_s)  -- the pivot left alone: its own drift
    local drift = drift_rate()
    attempts = attempts + 1
    local sign = (tlm("pivot_deg") > 0) and -1 or 1  -- toward the middle of the travel
    local c = assert(cmd.pivot_pair{rate_deg_s = sign * test_deg / (2 * tau), tau_s = tau,
                                    why = string.format("pivot anomaly test %d", attempts)})
    local state = c:wait(600)
    local verified = false
    if state == "executed" then
      wait_for(function() return c.verification ~= "pending" end, scenario.half_nutation_s + tau + 120, "test pair verified")
      verified = c.verification == "verified"
    end
    log("test %d: pair #%d %s, verification %s (%s); drift %+.6f deg/s", attempts, c.id, state, c.verification,
        c.verification_reason, drift)
    if verified and math.abs(drift) <= drift_ok then
      check(true, "pivot answers again: test %d verified, drift %+.6f deg/s", attempts, drift)
      return
    end
    -- The deadline is a guard, not a check: nothing is logged as passed after a failed test.
    if now() + retest_s >= deadline then
      require_that(false, "pivot answers again within %s: it did not in %d tests", fmt_time(recover_timeout_s), attempts)
    end
    wait(retest_s)
  end
end)

step("Realign and restore the pivot schedule", function()
  detection.realign_pivot()
  wait(2 * scenario.telemetry_period_s)
  cmd.pivot_schedule(previous_schedule)
  axis.release("pivot")  -- the plan's pairs resume; the roll check below needs them
end)

step("Roll back within tolerance", function()
  recovery.check_back("pivot_disagree", "roll_est_err_deg", scenario.tolerances.roll_max_deg, settle_s, "roll", "pivot",
                      "release")
end)
