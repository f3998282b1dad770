test { duration = "1h", expect = "fail", expect_state = "failed", expect_checks = { passed = 1, failed = 1 },
       expect_error = "require_that_fails.lua:5: require_that failed: pivot at 1 deg (it is +0.000)" }
-- require_that stops the procedure when it does not hold (a failed check, exit 1).
require_that(tlm.time() == now(), "telemetry now")
require_that(tlm("pivot_deg") > 0.9, "pivot at 1 deg (it is %+.3f)", tlm("pivot_deg"))
error("not reached")
