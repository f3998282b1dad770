-- Fixture: a complete scenario (no extends) except for spacecraft.inertia_kgm2.Ix.
return {
  duration = "1d",
  spacecraft = {
    inertia_kgm2 = { Iy = 1850.0, Iz = 402.8 },
    wheel = { h_nominal_Nms = 53.67, h_min_Nms = 48.3, h_max_Nms = 59.0, torque_max_Nm = 0.1 },
    pivot = { max_deg = 4.0, rate_max_deg_s = 0.1 },
    torquer = { dipole_Am2 = 300.0, skew_deg = 60.0 },
  },
  orbit = {
    epoch_utc = "2026-03-20T00:00:00Z",
    a_km = 42166.9, e = 0.00007, i_deg = 2.0, raan_deg = 235.28, argp_deg = 23.05, nu_deg = 20.094,
  },
  environment = {
    magnetic_model = "constant", field_Bz_nT = 104.52,
    gravity_gradient = false, solar_pressure = false,
  },
  sensors = { earth_sensor_noise_var_rad2 = 7.925e-8, wheel_noise_var_Nms2 = 1.277e-3, telemetry_period_s = 2.0 },
  initial = { roll_deg = 0.5, pitch_deg = 0.05, yaw_deg = -0.3, rate_dev_deg_s = { 0, 0, 0 }, pivot_deg = 0 },
  estimator = {
    enabled = true,
    sigma0 = { yaw_deg = 1.0, roll_deg = 1.0, pitch_deg = 0.2, rate_rad_s = 1e-5, h_Nms = 0.5 },
    Q = { angle = 1e-16, rate = 1e-18, h_Nms2 = 1.277e-5 },
    R = { pitch_rad2 = 7.925e-8, roll_rad2 = 7.925e-8, h_Nms2 = 1.277e-3 },
  },
  control = {
    feedback = "estimate", uplink_delay_s = 0,
    pitch = { enabled = true, Kp_Nm_rad = 0.161, Kd_s = 70, update_s = 20 },
    pivot = { enabled = true, interval_s = 1800, first_s = 60, tau_s = 10, lead_s = 0 },
    torquer = { enabled = true, update_s = 16, threshold_deg = 0.05, delay_s = 0, law = "momentum" },
  },
  tolerances = { roll_max_deg = 0.35, pitch_rms_deg = 0.005, yaw_max_deg = 0.4, settle_s = 0 },
}
