test { duration = "10m", expect = "fail", expect_checks = { passed = 2, failed = 1 }, expect_state = "finished",
       expect_events = { "FAIL a check that fails (1 > 2)" } }
-- A failed check is recorded and the procedure goes on; the run then exits 1.
check(true, "a check that holds")
local r = check(1 > 2, "a check that fails (%d > %d)", 1, 2)
check(r == false, "check returns its result")
log("the procedure went on after a failed check")
