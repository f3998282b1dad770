-- Recovery from a Sun or Moon intrusion in the Earth sensor (issue 11): the
-- earth_sensor_jump alarm (the Earth sensor's mean innovation beyond what the dynamics
-- predict) and the ekf_divergence alarm (NIS) name this procedure. A bright body near the
-- Earth's limb makes the horizon look displaced toward it, so the sensor reports a roll and
-- pitch that are not the attitude, at the local times the season gives (the Sun: around
-- local midnight near the equinoxes). The filter must not follow it:
--   1. predict the body's intrusion windows from the ground's orbit and the Sun/Moon
--      ephemeris (detection.intrusion_windows: the body within the detector's field of the
--      limb) from now over horizon_s; the alarm must fall in one of them (else it is not an
--      intrusion: a bias or a failing sensor, and this procedure stops);
--   2. mask the Earth sensor in the filter over each window, padded by margin_s (h-only
--      updates: the attitude is propagated through the window);
--   3. wait for the current window to pass and the filter to re-converge;
--   4. check that the pointing is back within the scenario's tolerances.
--
-- Parameters (--answer NAME=VALUE): body = "auto" ("sun", "moon": which body to predict;
-- auto: the one whose window holds the alarm), alarm_wait_s = 86400, horizon_s = 172800,
-- margin_s = 300, converge_timeout_s = 7200, nis_ok = 6, settle_s = 1800.
-- Rehearsal grading: fault_at_s and max_latency_s = 900 check how long the detection took
-- (from the first time the body enters the sensor after fault_at_s).
local alarm_wait_s = param("alarm_wait_s", 86400)
local horizon_s = param("horizon_s", 2 * 86400)
local margin_s = param("margin_s", 300)
local converge_timeout_s = param("converge_timeout_s", 2 * 3600)
local nis_ok = param("nis_ok", 6)
local settle_s = param("settle_s", 1800)

local function intrusion_alarm()
  for _, key in ipairs({"earth_sensor_jump", "ekf_divergence"}) do
    local a = detection.alarm(key)
    if a ~= nil and a.active then return a end
  end
  return nil
end

precondition("Earth-sensor alarm (earth_sensor_jump or ekf_divergence) raised", function() return intrusion_alarm() ~= nil end,
             alarm_wait_s)
local alarm = intrusion_alarm()
log("Earth-sensor alarm: %s (raised %s)", alarm.text, fmt_time(alarm.t_s))

-- The window (of which body) that holds the alarm, and the body's windows ahead.
local body, current, windows
step("Predict the intrusion windows", function()
  local choice = param("body", "auto")
  local bodies = choice == "auto" and {"sun", "moon"} or {choice}
  for _, b in ipairs(bodies) do
    local list = detection.intrusion_windows(b, now() - 3600, now() + horizon_s)
    for _, w in ipairs(list) do
      if w.from - margin_s <= alarm.t_s and alarm.t_s <= w.to + margin_s then
        body, current, windows = b, w, list
      end
    end
    if body then break end
  end
  require_that(body ~= nil, "the alarm at %s falls in a predicted Sun or Moon intrusion window", fmt_time(alarm.t_s))
  log("%s intrusion %s - %s (peak %s); %d window(s) within %s", body, fmt_time(current.from), fmt_time(current.to),
      fmt_time(current.peak_s), #windows, fmt_time(horizon_s))
  local fault_at = param("fault_at_s", -1)
  if fault_at >= 0 then
    local onset = math.max(fault_at, current.from)
    check(alarm.t_s - onset <= param("max_latency_s", 900), "intrusion detected %.0f s after the %s entered the sensor",
          alarm.t_s - onset, body)
  end
end)

step("Mask the Earth sensor in the filter", function()
  for _, w in ipairs(windows) do
    if w.to + margin_s > now() then log("%s", ekf.mask_earth_sensor(math.max(now(), w.from - margin_s), w.to + margin_s)) end
  end
end)

step("Wait for the window to pass and the filter to re-converge", function()
  wait_until(current.to + margin_s)
  local resumed = now()
  local converged = wait_for(function()
    return now() - resumed >= 60 and tlm.mean("nis", 60) < nis_ok
  end, converge_timeout_s, "filter re-converged")
  require_that(converged, "filter re-converged within %s (mean NIS %.1f)", fmt_time(converge_timeout_s), tlm.mean("nis", 60))
end)

step("Pointing back within tolerances", function()
  wait(settle_s)
  local tol = scenario.tolerances
  local roll = tlm.max_abs("roll_est_err_deg", settle_s / 2)
  local yaw = tlm.max_abs("yaw_est_err_deg", settle_s / 2)
  check(roll <= tol.roll_max_deg, "roll error %.3f deg within %.2f deg", roll, tol.roll_max_deg)
  check(yaw <= tol.yaw_max_deg, "yaw error %.3f deg within %.2f deg", yaw, tol.yaw_max_deg)
end)
