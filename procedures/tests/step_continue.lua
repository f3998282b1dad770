test { duration = "10m", expect = "fail", expect_checks = { failed = 1 }, expect_state = "finished",
       expect_events = { "step 'optional' failed", "continued after:" } }
-- on_fail = "continue": the failure is a failed check and the procedure goes on.
local ok, err = step("optional", function() error("not this time") end, { on_fail = "continue" })
log("continued after: %s (%s)", tostring(err), tostring(ok))
