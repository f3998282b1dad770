test { duration = "1h", expect = "error", expect_error = "wait: only the procedure body can wait" }
-- A watchdog runs on every frame and must not wait.
watchdog(function() wait(1) end)
wait(60)
