test { duration = "10m", expect = "error", expect_error = "step_fails.lua:6: boom", expect_state = "failed",
       expect_events = { "step 'doomed' failed" } }
-- A failing step (on_fail = "abort", the default) stops the procedure with file:line.
step("doomed", function()
  wait(10)
  error("boom")
end)
error("not reached")
