test { duration = "1h", expect = "error", expect_state = "failed",
       expect_error = "runtime_error.lua:7: attempt to perform arithmetic on a nil value (local 'missing')",
       expect_events = { "procedure failed: " } }
-- A runtime error stops the procedure with file:line and a traceback; the session goes on.
wait(60)
local function compute(missing)
  return missing + 1
end
compute(nil)
