-- The inclined-orbit daily command plan, as a library: what a day needs, whether it is
-- feasible, the commands it schedules, and the pointing it achieved. procedures/daily_plan.lua
-- runs it day after day; tests use the parts.
--
-- Physics (docs/design.md, paper Sec. II and IV):
--   * Between pivot pairs the total angular momentum is fixed in inertial space. The yaw
--     tracking (torquer) keeps it on the target whose tilt on o1 is psidot_ref/w0 (the yaw
--     reference turns at the orbit rate, so the momentum must lead it by that angle).
--     The roll is then held at its reference by the pivot: the momentum's o1 tilt is
--     roll + pivot, so the pivot the day needs is
--         gamma(t) = m(t),   m(t) = psidot_ref(t)/w0 - phi_ref(t)
--     i.e. about +-(1 + re/(a - re)) i = +-2.36 deg at i = 2 deg.
--   * Each pair aims at the reference lead_s ahead (scenario control.pivot.lead_s), moves
--     the pivot by 2 rate tau (Eq. 31), so its predicted rate is the change of gamma from
--     one pair to the next over 2 tau. The session recomputes the rate from the estimated
--     roll when it arms the pair (Eq. 37): the schedule shows planned and final values.
--     While the momentum is still off its target (the torquer moves it at about M Bz / h),
--     the pivot needs m(t) + offset instead: the plan bounds the day by both.
--   * The wheel stays aligned with the total momentum (the body turns about it), so its
--     momentum changes only by the pitch-rate exchange: h(t) = h_now - Iz (thetadot_ref(t)
--     - thetadot_ref(now)). The ground loop's 20-s pitch-reference updates do that exchange.
local M = {}

local abs, max, min = math.abs, math.max, math.min

-- The pivot angle (deg) that holds the roll on its reference with the momentum on target:
-- ref(t).pivot_deg, the ideal pivot of control/pivot_control (m(t) above).

-- The day's plan from now: node crossings, pivot pairs with predicted rates, the pivot
-- and wheel momentum profiles, the routine pitch and torquer cycles, and the verdict.
function M.compute(t0, t1)
  local pv, wheel = scenario.pivot, scenario.wheel
  local p = { t0 = t0, t1 = t1, nodes = {}, pairs = {}, problems = {}, warnings = {} }
  p.elements = orbit.elements(t0)

  -- Node crossings (Eq. 8: the reference attitudes are functions of the time from the
  -- ascending node).
  local t = t0
  while true do
    local ta, td = orbit.next_ascending_node(t), orbit.next_descending_node(t)
    local tn = min(ta, td)
    if tn >= t1 then break end
    p.nodes[#p.nodes + 1] = { t = tn, kind = tn == ta and "ascending" or "descending" }
    t = tn + 1
  end

  -- Where the momentum is now: its o1 tilt is roll + pivot; off its target by `offset`
  -- until the torquer has moved it (about a day from the paper's initial state). The pivot
  -- then needs m(t) + offset; once on target, m(t). Both bound the day (conservative).
  local gamma_now = tlm("pivot_deg")
  local r0 = ref(t0)
  p.offset = tlm("roll_est_deg") + gamma_now - (r0.pivot_deg + r0.roll_deg)
  p.gamma_now = gamma_now

  -- Pivot pairs on the ground loop's cadence (same phase: first_s + k interval_s).
  local k = max(0, math.ceil((t0 - pv.first_s) / pv.interval_s - 1e-9))
  local prev = gamma_now
  p.rate_max = 0
  while true do
    local ts = pv.first_s + k * pv.interval_s
    if ts >= t1 then break end
    local g = ref(ts + pv.lead_s).pivot_deg + p.offset
    -- The first pair starts from where the pivot is; each later one moves it by what the
    -- ideal pivot changes over its interval (pivot.predict, the ground loop's prediction).
    local rate = #p.pairs == 0 and (g - prev) / (2 * pv.tau_s) or pivot.predict{ t = ts }.rate_deg_s
    p.pairs[#p.pairs + 1] = { t = ts, pivot_deg = g, rate_deg_s = rate }
    p.rate_max = max(p.rate_max, abs(rate))
    prev = g
    k = k + 1
  end

  -- Profiles every 10 minutes: the pivot (on target and with today's offset) and the
  -- wheel momentum.
  local h_now = tlm("h_est_Nms")
  local iz = scenario.inertia_kgm2.Iz
  p.target_min, p.target_max = math.huge, -math.huge
  p.pivot_min, p.pivot_max = gamma_now, gamma_now
  p.h_min, p.h_max = h_now, h_now
  p.pitch_ref_min, p.pitch_ref_max = r0.pitch_deg, r0.pitch_deg
  for ts = t0, t1, 600 do
    local r = ref(ts)
    local g = r.pivot_deg
    local h = h_now - iz * math.rad(r.pitch_rate_deg_s - r0.pitch_rate_deg_s)
    p.target_min, p.target_max = min(p.target_min, g), max(p.target_max, g)
    p.pivot_min, p.pivot_max = min(p.pivot_min, g, g + p.offset), max(p.pivot_max, g, g + p.offset)
    p.h_min, p.h_max = min(p.h_min, h), max(p.h_max, h)
    p.pitch_ref_min, p.pitch_ref_max = min(p.pitch_ref_min, r.pitch_deg), max(p.pitch_ref_max, r.pitch_deg)
  end
  for _, pair in ipairs(p.pairs) do
    p.pivot_min, p.pivot_max = min(p.pivot_min, pair.pivot_deg), max(p.pivot_max, pair.pivot_deg)
  end

  -- The routine cycles the ground loop runs all day.
  p.pitch_updates = math.floor((t1 - t0) / scenario.pitch.update_s)
  p.torquer_cycles = math.floor((t1 - t0) / scenario.torquer.update_s)

  -- Feasibility: pivot travel and rate, wheel range.
  local excursion = max(abs(p.pivot_min), abs(p.pivot_max))
  p.excursion = excursion
  if excursion > pv.max_deg then
    p.problems[#p.problems + 1] = string.format(
      "predicted pivot excursion %+.2f..%+.2f deg beyond its limit +-%.2f deg (i = %.2f deg; %+.2f..%+.2f deg with the momentum on target)",
      p.pivot_min, p.pivot_max, pv.max_deg, p.elements.i_deg, p.target_min, p.target_max)
  elseif excursion > 0.9 * pv.max_deg then
    p.warnings[#p.warnings + 1] = string.format("predicted pivot excursion %.2f deg within 10%% of its limit", excursion)
  end
  if p.rate_max > pv.rate_max_deg_s then
    p.problems[#p.problems + 1] = string.format("predicted pivot rate %.4f deg/s beyond its limit %.4f deg/s",
                                                p.rate_max, pv.rate_max_deg_s)
  end
  if p.h_min < wheel.h_min_Nms or p.h_max > wheel.h_max_Nms then
    p.problems[#p.problems + 1] = string.format(
      "predicted wheel momentum %.3f..%.3f N.m.s beyond its range %.3f..%.3f N.m.s",
      p.h_min, p.h_max, wheel.h_min_Nms, wheel.h_max_Nms)
  end
  p.feasible = #p.problems == 0
  p.verdict = p.feasible
      and string.format("feasible: pivot %+.2f..%+.2f deg (limit +-%.2f; %+.2f..%+.2f on target, momentum %+.2f deg off it now), wheel %.4f..%.4f N.m.s",
                        p.pivot_min, p.pivot_max, pv.max_deg, p.target_min, p.target_max, p.offset, p.h_min, p.h_max)
      or table.concat(p.problems, "; ")
  return p
end

-- Logs the plan and writes plan_dayN.csv to the run folder (when the run has one).
function M.report(p, day)
  log("day %d plan %s .. %s: %d node crossings, %d pivot pairs (max predicted rate %.4f deg/s), "
      .. "%d pitch-reference updates (theta_ref %+.4f..%+.4f deg), %d torquer cycles (%s law)",
      day, utc(p.t0), utc(p.t1), #p.nodes, #p.pairs, p.rate_max, p.pitch_updates,
      p.pitch_ref_min, p.pitch_ref_max, p.torquer_cycles, scenario.torquer.law)
  log("day %d plan: %s", day, p.verdict)
  for _, w in ipairs(p.warnings) do log("day %d plan warning: %s", day, w) end
  local rows = { "t_s,utc,item,value,unit" }
  local function row(t, item, value, unit)
    rows[#rows + 1] = string.format("%.1f,%s,%s,%s,%s", t, utc(t), item, value, unit)
  end
  for _, n in ipairs(p.nodes) do row(n.t, n.kind .. "_node", "", "") end
  for i, pair in ipairs(p.pairs) do
    row(pair.t, "pivot_pair_" .. i, string.format("%+.6f", pair.rate_deg_s), "deg/s")
    row(pair.t, "pivot_after_pair_" .. i, string.format("%+.4f", pair.pivot_deg), "deg")
  end
  -- Which orbit knowledge the day was planned with (issue 13), and its elements then.
  row(p.t0, "orbit_knowledge", '"' .. p.elements.knowledge .. '"', "")
  row(p.t0, "inclination", string.format("%.6f", p.elements.i_deg), "deg")
  row(p.t0, "node", string.format("%.4f", p.elements.raan_deg), "deg")
  row(p.t0, "pivot_excursion", string.format("%+.4f..%+.4f", p.pivot_min, p.pivot_max), "deg")
  row(p.t0, "wheel_momentum", string.format("%.4f..%.4f", p.h_min, p.h_max), "N.m.s")
  row(p.t0, "pitch_reference_updates", tostring(p.pitch_updates), "every " .. scenario.pitch.update_s .. " s")
  row(p.t0, "torquer_cycles", tostring(p.torquer_cycles), "every " .. scenario.torquer.update_s .. " s")
  row(p.t0, "verdict", '"' .. p.verdict .. '"', "")
  local ok, err = pcall(output.write, string.format("plan_day%d.csv", day), table.concat(rows, "\n") .. "\n")
  if not ok then log("plan_day%d.csv not written: %s", day, err) end
end

-- Schedules the day's pivot pairs (source "plan"); returns their handles.
function M.schedule(p, day)
  local handles, refused = {}, {}
  for i, pair in ipairs(p.pairs) do
    local c, err, rejected = schedule.at(pair.t, "pivot_pair", {
      closed_loop = true,
      why = string.format("day %d pair %d/%d, predicted %+.4f deg/s to pivot %+.3f deg", day, i, #p.pairs,
                          pair.rate_deg_s, pair.pivot_deg),
    })
    handles[#handles + 1] = c or rejected
    if not c then refused[#refused + 1] = err end
  end
  p.handles = handles
  check(#refused == 0, "day %d: %d pivot pairs scheduled%s", day, #handles - #refused,
        #refused > 0 and (", " .. #refused .. " refused: " .. refused[1]) or "")
  return handles
end

-- Runs the day: follows each pair to its outcome (a pair suspended by an operator hold or a
-- recovery procedure's claim of the pivot, or rejected, is reported), until t_end. Returns the counts.
function M.run(p, day, t_end)
  t_end = t_end or p.t1
  local n = { executed = 0, suspended = 0, rejected = 0, cancelled = 0 }
  for i, c in ipairs(p.handles or {}) do
    if c.t_tag >= t_end then break end
    wait_until(c.t_tag + 1)
    local state, reason = c.state, c.reason
    if state == "executed" then
      n.executed = n.executed + 1
    elseif state == "cancelled" and reason:find("suspended", 1, true) then
      n.suspended = n.suspended + 1
      log("day %d pair %d (#%d) %s", day, i, c.id, reason)
    elseif state == "rejected" then
      n.rejected = n.rejected + 1
      log("day %d pair %d (#%d) rejected: %s", day, i, c.id, reason)
    else
      n.cancelled = n.cancelled + 1
      log("day %d pair %d (#%d) %s %s", day, i, c.id, state, reason)
    end
  end
  wait_until(t_end)
  log("day %d: %d pairs executed, %d suspended (an operator hold or a procedure's claim), %d rejected, %d cancelled",
      day, n.executed, n.suspended, n.rejected, n.cancelled)
  p.outcome = n
  return n
end

-- The pointing checks over [max(from, settle), now]: what the operator sees (estimate -
-- reference) against the scenario's tolerances, then the service at the target (EIRP loss,
-- polarization error), appended to plan_dayN.csv when `day` is given. Returns false when
-- not checked (too soon).
function M.check_pointing(from, label, day)
  local tol = scenario.tolerances
  local start = max(from, tol.settle_s)
  local window = now() - start
  if window < 3600 then
    log("%s: pointing not checked (settling until %s)", label, fmt_time(tol.settle_s))
    return false
  end
  local roll = tlm.max_abs("roll_est_err_deg", window)
  local pitch = tlm.rms("pitch_est_err_deg", window)
  local yaw = tlm.max_abs("yaw_est_err_deg", window)
  check(roll <= tol.roll_max_deg, "%s: roll tracking max %.3f deg <= %.3f deg", label, roll, tol.roll_max_deg)
  check(pitch <= tol.pitch_rms_deg, "%s: pitch tracking rms %.4f deg <= %.4f deg", label, pitch, tol.pitch_rms_deg)
  check(yaw <= tol.yaw_max_deg, "%s: yaw tracking max %.3f deg <= %.3f deg", label, yaw, tol.yaw_max_deg)
  local line = string.format("%s %s..%s: roll max %.3f deg, pitch rms %.4f deg, yaw max %.3f deg (tolerances %.3f, %.4f, %.3f)",
                             label, fmt_time(start), fmt_time(now()), roll, pitch, yaw, tol.roll_max_deg,
                             tol.pitch_rms_deg, tol.yaw_max_deg)
  log("%s", line)
  pcall(output.append, "daily_report.txt", line .. "\n")
  M.check_service(start, window, label, day)
  return true
end

-- The customer's view (issue 14): EIRP loss and polarization error at the target, as the
-- operator sees them (from the estimated attitude), against tolerances.eirp_loss_max_dB and
-- pol_error_max_deg.
function M.check_service(start, window, label, day)
  local tol = scenario.tolerances
  local eirp = tlm.max_abs("eirp_loss_est_dB", window)
  local pol = tlm.max_abs("pol_error_est_deg", window)
  local beam = tlm.max_abs("beam_error_est_km", window)
  check(eirp <= tol.eirp_loss_max_dB, "%s: EIRP loss at the target max %.3f dB <= %.3f dB", label, eirp,
        tol.eirp_loss_max_dB)
  check(pol <= tol.pol_error_max_deg, "%s: polarization error max %.3f deg <= %.3f deg", label, pol,
        tol.pol_error_max_deg)
  local line = string.format("%s %s..%s: beam error max %.1f km, EIRP loss max %.3f dB, polarization error max %.3f deg "
                             .. "(tolerances %.3f dB, %.3f deg)", label, fmt_time(start), fmt_time(now()), beam, eirp, pol,
                             tol.eirp_loss_max_dB, tol.pol_error_max_deg)
  log("%s", line)
  pcall(output.append, "daily_report.txt", line .. "\n")
  if day then
    local t = now()
    local rows = string.format("%.1f,%s,beam_error_max,%.2f,km\n", t, utc(t), beam)
        .. string.format("%.1f,%s,eirp_loss_max,%.4f,dB\n", t, utc(t), eirp)
        .. string.format("%.1f,%s,eirp_loss_tolerance,%.4f,dB\n", t, utc(t), tol.eirp_loss_max_dB)
        .. string.format("%.1f,%s,pol_error_max,%.4f,deg\n", t, utc(t), pol)
        .. string.format("%.1f,%s,pol_error_tolerance,%.4f,deg\n", t, utc(t), tol.pol_error_max_deg)
    local ok, err = pcall(output.append, string.format("plan_day%d.csv", day), rows)
    if not ok then log("plan_day%d.csv: service rows not written: %s", day, err) end
  end
end

return M
