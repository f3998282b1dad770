-- Up to which inclination does the ±4° pivot carry the daily plan? i from 0.5° to 4°, three
-- days each (the pointing is checked on day 3, once settled). The plan refuses a day whose
-- predicted pivot excursion exceeds the limit, so `result` is the feasibility; the report
-- names the largest inclination at which it and every smaller one pass.
--   tiltops campaign procedures/campaigns/inclination_limit.lua --out campaigns/inclination
return {
  name = "inclination_limit",
  description = "Daily plan over i = 0.5..4 deg: pointing, pivot excursion and feasibility against the +-4 deg pivot",
  scenario = "koreasat_i2",
  procedure = "daily_plan.lua",
  duration = "3d",
  timeout = "20m",
  metrics = {
    "tracking.roll.max_deg", "tracking.yaw.max_deg", "pivot.min_deg", "pivot.max_deg",
    "checks.failed", "result",
  },
  sweep = { ["orbit.i_deg"] = { 0.5, 1, 1.5, 2, 2.5, 3, 3.25, 3.5, 3.75, 4 } },
}
