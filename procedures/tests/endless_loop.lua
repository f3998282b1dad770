test { duration = "1h", instruction_limit = 1000000, expect = "error", expect_state = "failed",
       expect_error = { "endless_loop.lua:", "procedure exceeded 1000000 Lua instructions without waiting (an endless loop?)" } }
-- A loop that never waits is stopped by the instruction-count hook, not a hung session.
wait(10)
local n = 0
while true do
  n = n + 1
end
