-- The paper's Fig. 5: "Simulation results by applying the pitch and roll actuation logics".
-- Pitch (Eq. 21) and roll by pivot pairs (Eq. 29) act on the TRUE attitude; there is no
-- yaw control, so the yaw drifts away from its reference (the paper's point: it needs the
-- torquer). The estimator still runs, so its columns exist for comparison, but nothing
-- uses it.
return {
  extends = "koreasat_i2",
  name = "paper_fig5",
  description = "Paper Fig. 5: pitch and pivot control on the true attitude, no torquer (yaw uncontrolled)",
  duration = "4d",
  estimator = { enabled = true },
  control = {
    feedback = "truth",
    torquer = { enabled = false },
  },
}
