-- Manual pivot trim: one nutation-free pivot pair (two pulses half a nutation period apart,
-- Eq. 27-28) that moves the roll by a chosen amount, with the automatic pivot schedule out
-- of the way while it runs. A pivot change dgamma moves the roll by -dgamma (Eq. 27 with
-- h_g ~ h), so the default trim cancels the mean estimated roll error of the last 10 min.
--
-- Parameters (--answer NAME=VALUE): trim_deg (the pivot change; default: the mean roll
-- error), max_trim_deg = 0.5. Prompt: "trim" (confirm the pair; default yes).
local max_trim = param("max_trim_deg", 0.5)
local measure_s = 600

precondition("pivot commanding not held by the operator", not held("pivot"))
precondition("pivot not near its limit", math.abs(tlm("pivot_deg")) < scenario.pivot.max_deg - max_trim)
precondition("10 min of telemetry", function() return tlm.stats("roll_est_err_deg", measure_s).count * scenario.telemetry_period_s >= measure_s end, 2 * measure_s)

local previous_schedule = status.pivot_schedule()
local before, trim

step("Measure the roll", function()
  before = tlm.mean("roll_est_err_deg", measure_s)
  trim = param("trim_deg", before)
  log("roll error (est - ref) mean %+.4f deg over %s; trim pivot by %+.4f deg", before, fmt_time(measure_s), trim)
  require_that(math.abs(trim) <= max_trim, "trim %+.3f deg within the %.2f deg a manual trim may move", trim, max_trim)
end)

local tau = scenario.pivot.tau_s
local rate = trim / (2 * tau)
if not confirm("trim", string.format("pivot pair of %+.3f deg (rate %+.5f deg/s for 2 x %.0f s) now?", trim, rate, tau), true) then
  log("trim not confirmed: nothing commanded")
  return
end

step("Suspend the automatic pivot pairs", function()
  -- Issue 29: the pivot is this procedure's until it ends (the daily plan's pairs beside it wait).
  local ok, why = axis.claim("pivot")
  require_that(ok, "pivot taken for the trim%s", ok and "" or (": " .. tostring(why)))
  cmd.pivot_schedule("off")
  local busy = wait_for(function() return tlm("pivot_rate_deg_s") == 0 end, 600, "pivot at rest")
  require_that(busy, "pivot at rest before the trim")
end)

local pivot_before = tlm("pivot_deg")
step("Trim", function()
  local c = assert(cmd.pivot_pair{rate_deg_s = rate, tau_s = tau, why = string.format("manual trim %+.3f deg", trim)})
  local state, reason = c:wait(60)
  require_that(state == "executed", "trim pair #%d executed (%s %s)", c.id, state, reason)
  wait(scenario.half_nutation_s + tau + 60)   -- both pulses done and a little settling
  check(math.abs(tlm("pivot_deg") - pivot_before - trim) < 0.01, "pivot moved by %+.3f deg (commanded %+.3f deg)",
        tlm("pivot_deg") - pivot_before, trim)
end)

step("Verify the roll", function()
  wait(measure_s)
  local after = tlm.mean("roll_est_err_deg", measure_s)
  local moved = after - before
  log("roll error mean %+.4f deg after the trim (moved %+.4f deg, expected %+.4f deg)", after, moved, -trim)
  check(math.abs(moved + trim) <= 0.5 * math.abs(trim) + 0.05, "roll moved by %+.3f deg for a %+.3f deg trim (Eq. 27: -dgamma)",
        moved, trim)
end)

step("Restore the pivot schedule", function() cmd.pivot_schedule(previous_schedule) end)
