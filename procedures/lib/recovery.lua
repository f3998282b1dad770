-- What the recovery procedures for a mechanism share (pivot_anomaly.lua, torquer_anomaly.lua):
-- the alarm that calls for them, the rehearsal's grading of how long the detection took, and
-- the closing check that the pointing came back.
local M = {}

-- The alarm that names `procedure`: `limit_key` (e.g. "pivot_disagree") while active, or an
-- unacknowledged failed verification of one of its axis' commands; nil when neither is up.
function M.alarm(limit_key, procedure)
  local a = detection.alarm(limit_key)
  if a ~= nil and a.active then return a end
  local c = detection.alarm("command_unverified")
  if c ~= nil and not c.acknowledged and c.procedure == procedure then return c end
  return nil
end

-- Waits (precondition) up to the `alarm_wait_s` parameter for that alarm, with the axis not
-- held by the operator, and returns it. `what` names the anomaly in the checks ("pivot").
function M.wait_for_alarm(limit_key, procedure, what, axis, default_wait_s)
  precondition(string.format("%s anomaly alarm (%s or a failed %s verification) raised", what, limit_key, what),
               function() return M.alarm(limit_key, procedure) ~= nil end, param("alarm_wait_s", default_wait_s))
  precondition(string.format("%s commanding not held by the operator", axis), not held(axis))
  M.take(axis)
  return M.alarm(limit_key, procedure)
end

-- Rehearsal grading: with the `fault_at_s` parameter (when the instructor's fault began), a
-- check that the alarm came within `max_latency_s` (default `default_max_s`) of it.
function M.grade_latency(alarm, what, default_max_s)
  local fault_at = param("fault_at_s", -1)
  if fault_at < 0 then return end
  local latency = alarm.t_s - fault_at
  check(latency <= param("max_latency_s", default_max_s), "%s anomaly detected %.0f s after it began", what, latency)
end

-- The end of a recovery: waits up to settle_s for `limit_key` to be clear and the last half
-- hour of `channel` (an error, deg) within `tol_deg`, and checks it. `what` is "roll" or
-- "yaw", `mechanism` "pivot" or "torquer", `since` what the time counts from ("release").
function M.check_back(limit_key, channel, tol_deg, settle_s, what, mechanism, since)
  local back = wait_for(function()
    local a = detection.alarm(limit_key)
    return (a == nil or not a.active) and tlm.max_abs(channel, 1800) <= tol_deg
  end, settle_s, what .. " within tolerance")
  check(back, "%s error %.3f deg within %.2f deg and the %s agreeing with its commands within %s of the %s", what,
        tlm.max_abs(channel, 1800), tol_deg, mechanism, fmt_time(settle_s), since)
end

-- Axis ownership (issue 29): takes `name` ("pivot", "torquer") for the procedure, so that the
-- daily plan's and the ground loop's automatic commands on it are suspended (cancelled when
-- due, with the reason) while it works beside the plan. A precondition: refused (another
-- procedure holds it, or the operator), the procedure stops before it commands anything.
-- The engine gives the axis back when the procedure ends; axis.release gives it back sooner.
function M.take(name)
  local ok, why = axis.claim(name)
  precondition(ok and string.format("%s taken for the recovery", name)
               or string.format("%s taken for the recovery: %s", name, why), ok)
end

return M
