test { duration = "1h", instruction_limit = 1000000, expect = "error", expect_state = "failed",
       expect_error = "procedure exceeded 1000000 Lua instructions" }
-- pcall cannot keep an endless loop going once it has been stopped.
while true do
  pcall(function() while true do end end)
end
