-- Is the filter consistent? The paper's Fig. 8 case (the EKF of Eqs. 33-36 started at zero
-- while the truth starts at roll 0.5°, yaw -0.3°, pitch 0.05°; pitch loop only) with 100
-- different noise realisations (seeds 1..100). At 30 min, 1 h and 2 h the yaw estimation
-- error is set against the filter's own 1-σ: a consistent filter has |error| < σ in about
-- 68 % of the runs and < 2σ in about 95 %, RMS(error/σ) ≈ 1.
--   tiltops campaign procedures/campaigns/ekf_monte_carlo.lua --out campaigns/ekf
return {
  name = "ekf_monte_carlo",
  description = "Paper Fig. 8 (EKF convergence, 2 h) over 100 seeds: yaw error percentiles against the filter's sigma",
  scenario = "paper_fig8",
  duration = "2h",
  timeout = "10m",
  metrics = {
    "ekf_error.t_30min.yaw_deg", "ekf_error.t_1h.yaw_deg", "ekf_error.t_2h.yaw_deg",
    "ekf_error.t_30min.yaw_sigma_deg", "ekf_error.t_1h.yaw_sigma_deg", "ekf_error.t_2h.yaw_sigma_deg",
    "ekf_error.t_2h.roll_deg", "ekf_error.t_2h.pitch_deg",
  },
  consistency = {
    { error = "ekf_error.t_30min.yaw_deg", sigma = "ekf_error.t_30min.yaw_sigma_deg" },
    { error = "ekf_error.t_1h.yaw_deg", sigma = "ekf_error.t_1h.yaw_sigma_deg" },
    { error = "ekf_error.t_2h.yaw_deg", sigma = "ekf_error.t_2h.yaw_sigma_deg" },
  },
  bands = { "yaw_ekf_err_deg", "roll_ekf_err_deg" },
  telemetry_every = "10s",  -- the first minutes of convergence are the interesting part of a band
  monte_carlo = { runs = 100, seed0 = 1 },
}
