-- KOREASAT F1 in a 2-degree inclined geostationary orbit: the paper's case
-- ("Attitude Control of a Bias Momentum Geostationary Satellite in an Inclined Orbit").
--
-- Units are in the field names: SI, angles in degrees unless a name says _rad. The paper's
-- imperial numbers stand in the comments; IN_LBF (= 0.112984829 N·m per in·lbf) is
-- available to scenario files that prefer to write them as such.
return {
  name = "koreasat_i2",
  description = "KOREASAT F1, i = 2 deg, full ground loop on the estimated attitude",
  seed = 20000209,
  duration = "4d",

  spacecraft = {
    -- Ix = 16,533, Iy = 16,374, Iz = 3,565 in·lbf·s²
    inertia_kgm2 = { Ix = 16533 * IN_LBF, Iy = 16374 * IN_LBF, Iz = 3565 * IN_LBF },
    wheel = {
      h_nominal_Nms = 475 * IN_LBF,      -- 475 in·lbf·s = 53.67 N·m·s
      -- Speed-modulation range ±10 % of nominal: the pitch loop moves h by well under
      -- 0.1 N·m·s at i = 2°, so the range only bounds faults and bad commands.
      h_min_Nms = 0.9 * 475 * IN_LBF,
      h_max_Nms = 1.1 * 475 * IN_LBF,
      torque_max_Nm = 0.1,
    },
    pivot = {
      -- Roll pointing at i = 2° with the yaw on its reference needs a pivot swing of
      -- about ±(1 + re/(a − re))·i ≈ ±2.4° (the momentum sits on the Earth's axis while
      -- the body rolls to the target); ±4° leaves 1.6° for transients and trims.
      max_deg = 4.0,
      -- A pair moves the pivot by 2·rate·τ; 0.1°/s with τ = 10 s allows 2° per pair,
      -- four times the largest step the daily plan needs.
      rate_max_deg_s = 0.1,
    },
    torquer = { dipole_Am2 = 300.0, skew_deg = 60.0 },   -- Eq. 17: M = 300 A·m², β = 60°
  },

  orbit = {
    -- The paper gives elements but no epoch. This one puts their mean longitude at 116.0° E,
    -- KOREASAT F1's slot (found with GMST IAU 1982; IAU 2006/2000A moves the fitted IESS-412
    -- LM0 from 116.00034° to 116.00032° E); the attitude results do not depend on it
    -- (only the tilted-dipole and solar models would). The elements are to the mean equator
    -- and equinox of the epoch (i = 2° to the Earth's equator, what Eqs. 1–8 need);
    -- procedures/orbits/koreasat_116e.opm is the same orbit in EME2000.
    frame = "mean_of_date",
    epoch_utc = "2026-03-19T22:59:41Z",
    slot_lon_deg = 116.0,
    a_km = 42166.9, e = 0.00007, i_deg = 2.0,
    raan_deg = 235.28, argp_deg = 23.05, nu_deg = 20.094,
  },

  environment = {
    magnetic_model = "constant",       -- Eq. 16: B ≈ Bz b3
    field_Bz_nT = 104.52,              -- 9.25e-7 in·lbf/(A·m²) in the paper
    dipole_tilt_deg = 11.5,            -- used by magnetic_model = "tilted_dipole" only
    gravity_gradient = false,
    solar_pressure = false,
    solar_torque_Nm = 5e-6,
  },

  sensors = {
    earth_sensor_noise_var_rad2 = 7.925e-8,   -- roll and pitch (R of Eq. 36)
    -- 0.1 (in·lbf·s)² as printed for h in R: 1.277e-3 (N·m·s)², σ = 0.036 N·m·s.
    wheel_noise_var_Nms2 = 0.1 * IN_LBF * IN_LBF,
    telemetry_period_s = 2.0,
  },

  initial = {   -- the paper's initial errors; rates are those of the orbit frame
    roll_deg = 0.5, pitch_deg = 0.05, yaw_deg = -0.3,
    rate_dev_deg_s = { 0.0, 0.0, 0.0 },
    pivot_deg = 0.0,
  },

  estimator = {
    enabled = true,
    -- Initial estimate: zero attitude, orbit-frame rate, nominal wheel momentum.
    -- 1-σ initial uncertainty: 1° in yaw and roll, 0.2° in pitch, 1e-5 rad/s in rate,
    -- 0.5 N·m·s in h. Chosen after trials as in the paper.
    sigma0 = { yaw_deg = 1.0, roll_deg = 1.0, pitch_deg = 0.2, rate_rad_s = 1e-5, h_Nms = 0.5 },
    -- Eq. 36 as printed, per 2-s step; the h terms printed in (in·lbf·s)².
    Q = { angle = 1e-16, rate = 1e-18, h_Nms2 = 1e-3 * IN_LBF * IN_LBF },
    R = { pitch_rad2 = 7.925e-8, roll_rad2 = 7.925e-8, h_Nms2 = 0.1 * IN_LBF * IN_LBF },
  },

  control = {
    feedback = "estimate",      -- "truth" reproduces the paper's Fig. 5
    uplink_delay_s = 0.0,
    pitch = {
      enabled = true,
      -- Iz θ̈ + ḣ = Tz with ḣ = Kp(θ + Kd θ̇): ωn = √(Kp/Iz) = 0.02 rad/s, ζ = Kp·Kd/(2 Iz ωn) = 0.7.
      Kp_Nm_rad = 0.02 * 0.02 * 3565 * IN_LBF,
      Kd_s = 2 * 0.7 / 0.02,
      update_s = 20.0,
    },
    pivot = {
      enabled = true,
      interval_s = 1800.0,
      first_s = 60.0,
      tau_s = 10.0,
      -- Aim each pair at the reference (and the predicted natural roll drift) a quarter
      -- hour ahead, the middle of the interval it must hold: halves the worst roll error.
      -- 0 is the paper's Eq. 37 as printed.
      lead_s = 900.0,
    },
    torquer = {
      enabled = true,
      update_s = 16.0,
      threshold_deg = 0.05,
      delay_s = 0,              -- 0: half the nutation period, as in the paper
      -- "paper": polarity from the yaw error alone (Eq. 32). Held on, a body-fixed torque is
      -- a constant torque in the rotating orbit frame: the momentum then circles a point
      -- offset by T/(h ω0) ≈ 0.23° in yaw instead of reaching its target, and the error
      -- need never change sign (measured: 0.23–0.56° yaw error for days).
      -- "momentum": polarity from the momentum-direction error projected on the torque
      -- direction (the roll channel φ̂ + γ − ψ̇_ref/ω0 is measured directly), which the
      -- torque always reduces. See docs/physics.md, "Physics notes".
      law = "momentum",
    },
  },

  tolerances = {                -- what the daily plan checks after settling
    roll_max_deg = 0.35, pitch_rms_deg = 0.005, yaw_max_deg = 0.4, settle_s = 2 * 86400,
    eirp_loss_max_dB = 0.5, pol_error_max_deg = 0.5,   -- service, at the target
  },

  -- What the customer on the ground sees (procedures/scenarios/README.md, "Service").
  -- No target: the slot's sub-satellite point, which is what Eqs. 5-7 aim at.
  service = {
    beam = { peak_eirp_dBW = 49.0, beamwidth_3dB_deg = 3.0 },   -- a Ku coverage beam
    polarization = { kind = "linear", angle_deg = 0.0 },
  },
  stations = {   -- Seoul: a fixed TVRO dish, a step-tracking and a program-tracking antenna
    { name = "seoul_1m2", lat_deg = 37.5, lon_deg = 127.0, alt_m = 50, antenna_diameter_m = 1.2,
      frequency_GHz = 12.0, tracking = "fixed", loss_limit_dB = 3.0 },
    { name = "seoul_4m5", lat_deg = 37.5, lon_deg = 127.0, alt_m = 50, antenna_diameter_m = 4.5,
      frequency_GHz = 12.0, tracking = "step", loss_limit_dB = 1.0 },
    { name = "seoul_9m", lat_deg = 37.5, lon_deg = 127.0, alt_m = 50, antenna_diameter_m = 9.0,
      frequency_GHz = 12.0, tracking = "program", loss_limit_dB = 0.5 },
  },
}
