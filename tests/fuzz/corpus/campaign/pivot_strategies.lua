-- The trade a ground team makes between command load and roll pointing: the ground loop's
-- pivot pulse pairs every 30 min aimed with the paper's Eq. 37 (lead_s = 0) or a quarter
-- interval ahead (lead_s = 900), pairs every 10 and 5 minutes, and the continuous
-- feed-forward of the ideal pivot profile γ* = ψ̇_ref/ω0 − φ_ref (control.pivot.mode =
-- "continuous": one rate pulse every update_s). Three days on the estimated attitude; the
-- tracking metrics are over the last day, commands over all three.
--   tiltops campaign procedures/campaigns/pivot_strategies.lua --out campaigns/pivot
return {
  name = "pivot_strategies",
  description = "Pivot strategies: pairs every 30/10/5 min (lead 0 = Eq. 37, or aimed ahead) vs continuous feed-forward",
  scenario = "koreasat_i2",
  duration = "3d",
  timeout = "20m",
  metrics = {
    "tracking.roll.rms_deg", "tracking.roll.max_deg", "tracking.yaw.max_deg",
    "pivot.min_deg", "pivot.max_deg", "commands.by_source_excluding_pitch_ref.ground_loop",
  },
  cases = {
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 1800, ["control.pivot.lead_s"] = 0 },
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 1800, ["control.pivot.lead_s"] = 900 },
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 600, ["control.pivot.lead_s"] = 0 },
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 600, ["control.pivot.lead_s"] = 300 },
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 300, ["control.pivot.lead_s"] = 0 },
    { ["control.pivot.mode"] = "pairs", ["control.pivot.interval_s"] = 300, ["control.pivot.lead_s"] = 150 },
    { ["control.pivot.mode"] = "continuous", ["control.pivot.update_s"] = 600 },
    { ["control.pivot.mode"] = "continuous", ["control.pivot.update_s"] = 60 },
  },
}
