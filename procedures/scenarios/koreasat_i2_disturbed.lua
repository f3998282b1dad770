-- The default case with the environment the paper leaves out: a tilted-dipole field
-- (the torquer's torque then varies over the day and has a pitch part), gravity gradient
-- and a solar-pressure torque. The ground filter does not model the disturbances (it
-- knows the field only), so this is what the ground loop faces when the paper's
-- simplifications do not hold. Compare its summary.json with koreasat_i2's.
return {
  extends = "koreasat_i2",
  name = "koreasat_i2_disturbed",
  description = "KOREASAT i = 2 deg with tilted-dipole field, gravity gradient and solar pressure",
  environment = {
    magnetic_model = "tilted_dipole",
    dipole_tilt_deg = 11.5,
    gravity_gradient = true,
    solar_pressure = true,
    solar_torque_Nm = 5e-6,
  },
  -- The filter does not model the disturbance torques (≈ 5e-6 N·m): with the paper's rate
  -- process noise (1e-18 (rad/s)² per step) it is inconsistent here (mean NIS ≈ 20, its σ a
  -- hundredth of its error). A rate noise that covers what the unmodelled torques do over a
  -- step keeps it consistent (mean NIS ≈ 3; a few roll frames a day just outside 3σ). The
  -- measured figures: docs/physics.md, "Beyond the paper's simplifications"
  -- (scripts/physics-tables.sh); tests/scripting/disturbed_filter_test.cpp.
  estimator = { Q = { rate = 1e-13 } },
}
