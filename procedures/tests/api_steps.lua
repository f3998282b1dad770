test { duration = "1h", expect = "pass", expect_checks = { failed = 0 },
       expect_events = { "step 'flaky' failed (", "retrying (1)" } }
-- Named steps: what they return, nesting, where the procedure is, retry on failure.
local ok, a, b = step("returns values", function() wait(10); return 1, 2 end)
check(ok == true and a == 1 and b == 2, "step returns true and the body's results")
step("outer", function()
  step("inner", function()
    check(status.procedure().step == "inner", "the current step is the innermost (%s)", status.procedure().step)
    wait(5)
  end)
  check(status.procedure().step == "outer", "back in the outer step")
end)
check(status.procedure().step == "", "no step outside of steps")
local tries = 0
local flaky = step("flaky", function()
  tries = tries + 1
  if tries < 2 then error("first try fails") end
end, { on_fail = "retry", retries = 2 })
check(flaky and tries == 2, "on_fail = \"retry\" runs the step again (%d tries)", tries)
