test { duration = "1h", operator_lines = "00:10:00 proc abort\n", expect = "fail", expect_state = "aborted",
       expect_error = "aborted by the operator at", expect_events = { "procedure aborted: aborted by the operator" } }
-- proc abort stops the procedure where it is; the run exits 1.
step("long wait", function() wait(3000) end)
error("not reached")
