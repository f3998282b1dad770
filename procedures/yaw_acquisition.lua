-- Yaw acquisition: from the normal-mode attitude (the paper's initial state: yaw -0.3 deg,
-- roll +0.5 deg off, the estimator starting from zero), the procedure takes the torquer
-- and drives the estimated yaw onto its reference, then hands the torquer back to the
-- ground loop's automatic logic.
--
-- The polarity follows the momentum-direction error projected on the torque direction
-- (the scenario's "momentum" law; Eq. 32's threshold and delay): the body-fixed torque
-- M x B turns the momentum, and the roll channel phi_est + pivot - psidot_ref/w0 and the
-- yaw channel psi_ref - psi_est are its two components. The momentum takes about a day to
-- move (~1 N.m.s at ~3e-5 N.m): this is a long procedure.
--
-- Parameters (--answer NAME=VALUE): yaw_tol_deg = 0.1 (rms of the estimated yaw error over
-- settled_s), settled_s = 7200, timeout_s = 172800.
local tol = param("yaw_tol_deg", 0.1)
local settled_s = param("settled_s", 7200)
local timeout_s = param("timeout_s", 2 * 86400)

precondition("torquer not held by the operator", not held("torquer"))
precondition("estimator converged (yaw 1-sigma below 0.5 deg)", function() return tlm("yaw_sigma_deg") < 0.5 end, 3600)

local beta = math.rad(scenario.torquer.skew_deg)
local w0 = scenario.omega0_rad_s
local threshold = scenario.torquer.threshold_deg
local delay = scenario.torquer.delay_s
local period = scenario.torquer.update_s

-- Eq. 32 switching with threshold and delay, on the momentum-direction error (deg).
local function momentum_error()
  local r = ref()
  local roll_channel = tlm("roll_est_deg") + tlm("pivot_deg") - r.yaw_rate_deg_s / w0
  local yaw_error = r.yaw_deg - tlm("yaw_est_deg")
  return math.cos(beta) * roll_channel + math.sin(beta) * yaw_error, yaw_error
end

local polarity, on_sign, since = 0, 0, nil
local function update(e)
  local sign = e > 0 and 1 or (e < 0 and -1 or 0)
  if polarity == 0 then
    if math.abs(e) > threshold then
      since = since or now()
      if now() - since >= delay then polarity, on_sign, since = -sign, sign, nil end
    else
      since = nil
    end
  elseif sign == -on_sign or math.abs(e) < 0.5 * threshold then
    since = since or now()
    if now() - since >= delay then polarity, since = 0, nil end
  else
    since = nil
  end
  return polarity
end

local previous_mode = status.torquer_auto() and "auto" or "manual"
local t_start = now()

step("Take the torquer", function()
  -- Issue 29: the torquer is this procedure's until it ends (a plan's torquer commands wait).
  local ok, why = axis.claim("torquer")
  require_that(ok, "torquer taken for the acquisition%s", ok and "" or (": " .. tostring(why)))
  cmd.torquer_mode("manual")
  if status.torquer_polarity() ~= 0 then assert(cmd.torquer{polarity = 0, why = "yaw acquisition starts"}) end
end)

-- The torquer must not stay on if the procedure is paused for long: the watchdog turns it
-- off when the yaw error has changed sign while nobody was looking.
watchdog(function()
  if status.procedure().state == "paused" and status.torquer_polarity() ~= 0 then
    local _, yaw_error = momentum_error()
    if yaw_error * status.torquer_polarity() > 0 then
      cmd.torquer{polarity = 0, why = "procedure paused: torquer off"}
    end
  end
end, { period_s = 60, name = "torquer while paused" })

local acquired = step("Drive the yaw onto its reference", function()
  local deadline = now() + timeout_s
  local commanded = 0
  while now() < deadline do
    local e, yaw_error = momentum_error()
    local p = update(e)
    if p ~= commanded then
      assert(cmd.torquer{polarity = p, why = string.format("momentum error %+.3f deg, yaw error %+.3f deg", e, yaw_error)})
      commanded = p
    end
    if now() - t_start >= settled_s and tlm.rms("yaw_est_err_deg", settled_s) < tol then
      log("yaw acquired at %s: rms %.3f deg over %s", fmt_time(), tlm.rms("yaw_est_err_deg", settled_s), fmt_time(settled_s))
      return
    end
    wait(period)
  end
  error(string.format("yaw not acquired within %s (rms %.3f deg over the last %s)", fmt_time(timeout_s),
                      tlm.rms("yaw_est_err_deg", settled_s), fmt_time(settled_s)))
end)

step("Hand the torquer back", function()
  if status.torquer_polarity() ~= 0 then assert(cmd.torquer{polarity = 0, why = "yaw acquired"}) end
  cmd.torquer_mode(previous_mode == "auto" and "auto" or "manual")
end)

check(acquired and tlm.rms("yaw_est_err_deg", settled_s) < tol,
      "yaw acquired in %s: rms %.3f deg over %s < %.3f deg", fmt_time(now() - t_start),
      tlm.rms("yaw_est_err_deg", settled_s), fmt_time(settled_s), tol)
