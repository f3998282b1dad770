test { duration = "1h", instruction_limit = 1000000, expect = "error", expect_state = "failed",
       expect_error = { "procedure exceeded 1000000 Lua instructions without waiting (an endless loop?)" } }
-- Every coroutine inherits the count hook, but they all draw on the one budget of the
-- resume: a loop that makes a fresh coroutine for each chunk of work is stopped too.
while true do
  coroutine.wrap(function() for i = 1, 400000 do end end)()
end
