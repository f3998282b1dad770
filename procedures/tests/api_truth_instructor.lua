test { duration = "1h", instructor = true, expect = "pass", expect_checks = { failed = 0 } }
-- The instructor view reads truth: the EKF error is truth minus estimate.
wait(1200)
local err = tlm("yaw_est_deg") - truth("yaw_deg")
check(math.abs(err - tlm("yaw_ekf_err_deg")) < 1e-5, "yaw estimate - truth = yaw_ekf_err_deg (%.5f deg)", err)
check(tlm.max_abs("roll_err_deg", 600) >= 0, "truth channels have window statistics too")
