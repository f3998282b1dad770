test { duration = "1h", operator_lines = "00:05:00 proc pause\n00:25:00 proc resume\n", expect = "pass",
       expect_checks = { failed = 0 }, expect_events = { "paused by the operator", "resumed by the operator" } }
-- proc pause defers the procedure's wake-ups; proc resume runs what became due.
wait(600)   -- due at 00:10:00, while paused
check(now() == 1500, "a wake-up due while paused runs at the resume (t = %.0f)", now())
