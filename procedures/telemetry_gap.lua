-- Recovery from a telemetry gap (issue 11): the tlm_age alarm names this procedure, and so
-- does earth_sensor_data (an Earth-sensor dropout: frames come, without roll and pitch).
-- No frames (or no roll and pitch) reach the ground: the filter propagates blind and the
-- ground loop would compute its pivot pairs and torquer switches from a stale estimate. So:
--   1. hold automatic pivot and torquer commanding (the pitch-reference updates are open
--      loop from the reference model: they go on);
--   2. wait for frames with roll and pitch to come back;
--   3. let the filter re-converge: the mean NIS over the last minute back under nis_ok and
--      the roll and pitch σ back under sigma_ok_deg;
--   4. release, and check that the pointing is back within the scenario's tolerances.
--
-- Parameters (--answer NAME=VALUE): alarm_wait_s = 86400 (how long to wait for the alarm
-- when started before it), gap_timeout_s = 21600, converge_timeout_s = 7200, nis_ok = 6,
-- sigma_ok_deg = 0.01, settle_s = 1800 (pointing judged this long after the release).
-- Rehearsal grading: fault_at_s (when the instructor's fault began) and max_latency_s = 30
-- check how long the detection took.
local alarm_wait_s = param("alarm_wait_s", 86400)
local gap_timeout_s = param("gap_timeout_s", 6 * 3600)
local converge_timeout_s = param("converge_timeout_s", 2 * 3600)
local nis_ok = param("nis_ok", 6)
local sigma_ok = param("sigma_ok_deg", 0.01)
local settle_s = param("settle_s", 1800)
local period = scenario.telemetry_period_s

-- Raised, active or not: a procedure's waits are evaluated as frames reach the ground, so
-- the first chance to see the alarm may be the frame that ends the gap (and clears it).
precondition("telemetry gap alarm (tlm_age or earth_sensor_data) raised", function()
  return detection.alarm("tlm_age") ~= nil or detection.alarm("earth_sensor_data") ~= nil
end, alarm_wait_s)

local alarm = detection.alarm("tlm_age") or detection.alarm("earth_sensor_data")
log("telemetry gap: %s (raised %s)", alarm.text, fmt_time(alarm.t_s))
local fault_at = param("fault_at_s", -1)
if fault_at >= 0 then
  local latency = alarm.t_s - fault_at
  check(latency <= param("max_latency_s", 30), "telemetry gap detected %.0f s after it began", latency)
end

local was_held = { pivot = held("pivot"), torquer = held("torquer") }
step("Hold automatic commanding", function()
  hold("pivot")
  hold("torquer")
end)

local gap_end
step("Wait for frames", function()
  local back = wait_for(function()
    local roll = tlm("roll_meas_deg")
    return now() - tlm.time() <= period and roll == roll  -- a frame, with roll (not NaN)
  end, gap_timeout_s, "telemetry back")
  require_that(back, "telemetry back within %s", fmt_time(gap_timeout_s))
  gap_end = now()
  log("telemetry back at %s after a gap of %.0f s", fmt_time(gap_end), gap_end - alarm.t_s + 3 * period)
end)

step("Re-converge the filter", function()
  local converged = wait_for(function()
    if now() - gap_end < 60 then return false end  -- a minute of frames in the NIS window
    return tlm.mean("nis", 60) < nis_ok and tlm("roll_sigma_deg") < sigma_ok and tlm("pitch_sigma_deg") < sigma_ok
  end, converge_timeout_s, "filter re-converged")
  require_that(converged, "filter re-converged within %s (mean NIS %.1f, roll σ %.4f deg)", fmt_time(converge_timeout_s),
               tlm.mean("nis", 60), tlm("roll_sigma_deg"))
  log("filter re-converged %.0f s after the frames came back: mean NIS %.2f, roll σ %.4f deg", now() - gap_end,
      tlm.mean("nis", 60), tlm("roll_sigma_deg"))
end)

step("Release automatic commanding", function()
  if not was_held.pivot then release("pivot") end
  if not was_held.torquer then release("torquer") end
end)

step("Pointing back within tolerances", function()
  wait(settle_s)
  local tol = scenario.tolerances
  local roll = tlm.max_abs("roll_est_err_deg", settle_s / 2)
  local yaw = tlm.max_abs("yaw_est_err_deg", settle_s / 2)
  check(roll <= tol.roll_max_deg, "roll error %.3f deg within %.2f deg", roll, tol.roll_max_deg)
  check(yaw <= tol.yaw_max_deg, "yaw error %.3f deg within %.2f deg", yaw, tol.yaw_max_deg)
end)
