-- The paper's Fig. 8: "Simulation results of the Kalman filter run", the first 2 h.
-- The filter (Eqs. 33-36) starts at zero while the truth starts at roll 0.5°, yaw -0.3°,
-- pitch 0.05°; the figure shows the estimation errors. Only the onboard pitch loop stays
-- (it is onboard, with its ground reference updates); the pivot and torquer are not
-- commanded, so the estimator sees the free roll/yaw nutation and orbital coupling.
return {
  extends = "koreasat_i2",
  name = "paper_fig8",
  description = "Paper Fig. 8: EKF convergence over the first 2 h; pitch loop only, no pivot or torquer commands",
  duration = "2h",
  estimator = { enabled = true },
  control = {
    pivot = { enabled = false },
    torquer = { enabled = false },
  },
}
