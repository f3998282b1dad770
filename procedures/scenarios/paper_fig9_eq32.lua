-- The paper's Fig. 9 case with the yaw torquer logic exactly as printed (Eq. 32: polarity
-- from the yaw error alone). Kept to show what that logic does over several days: once the
-- momentum is near its target, a polarity held on makes it circle a point offset by
-- T/(h ω0) ≈ 0.23° in yaw, the yaw error stops changing sign, and the torquer stays on.
-- Compare its summary.json with paper_fig9.lua's (the "momentum" law).
return {
  extends = "paper_fig9",
  name = "paper_fig9_eq32",
  description = "Paper Fig. 9 with the Eq. 32 yaw-error torquer logic as printed",
  control = { torquer = { law = "paper" } },
}
