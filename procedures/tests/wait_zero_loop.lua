test { duration = "1h", expect = "error", expect_error = "without letting time pass (a wait(0) loop?)" }
-- A procedure that waits without time passing would hold the clock: stopped.
while true do wait(0) end
