test { duration = "1h", expect = "fail", expect_error = "precondition not met: the moon is full",
       expect_state = "failed", expect_checks = { passed = 1, failed = 1 } }
-- A precondition that does not hold stops the procedure before it does anything.
precondition("telemetry flowing", function() return tlm.time() == now() end)
precondition("the moon is full", false)
cmd.pivot_step{deg = 0.1}   -- never sent
