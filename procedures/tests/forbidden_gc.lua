test { duration = "1h", expect = "error", expect_state = "failed",
       expect_error = { "forbidden_gc.lua:", "__gc finalizers are not allowed in the sandbox" } }
-- Lua runs finalizers with hooks off (and all of them when the state closes): an endless
-- loop in one could never be stopped, so a procedure cannot set one.
setmetatable({}, { __gc = function() while true do end end })
wait(10)
