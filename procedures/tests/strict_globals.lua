test { duration = "10m", expect = "pass", expect_checks = { failed = 0 } }
-- Strict globals, a read-only API, and no way around them.
local ok, err = pcall(function() return undefined_thing end)
check(not ok and err:find("undefined global 'undefined_thing'", 1, true), "reading an undefined global: %s", tostring(err))
ok, err = pcall(function() tlm = 1 end)
check(not ok and err:find("cannot assign to 'tlm'", 1, true), "assigning an API name: %s", tostring(err))
my_global = 5
check(my_global == 5, "a procedure may have globals of its own")
ok, err = pcall(function() cmd.pivot_step = nil end)
check(not ok and err:find("read-only", 1, true), "the API tables are read-only: %s", tostring(err))
ok, err = pcall(function() math.pi = 3 end)
check(not ok and err:find("read-only", 1, true), "the standard libraries are read-only")
check(getmetatable(_ENV) == "procedure environment", "the environment's metatable is locked")
check(not pcall(setmetatable, _ENV, nil), "setmetatable(_ENV) is refused")
check(getmetatable("") == "string", "the string metatable is locked")
for _, name in ipairs({ "os", "io", "load", "dofile", "loadfile", "package", "debug", "collectgarbage" }) do
  ok, err = pcall(function() return _ENV[name] end)
  check(not ok and err:find("not available in a procedure", 1, true), "%s is not available: %s", name, tostring(err))
end
local me = coroutine.running()
ok, err = pcall(coroutine.resume, me)
check(not ok and err:find("resumes the procedure itself", 1, true), "a procedure cannot resume itself: %s", tostring(err))
ok = pcall(coroutine.close, me)
check(not ok, "a procedure cannot close its own coroutine")
local inner = coroutine.wrap(function() coroutine.yield(1); return 2 end)
check(inner() == 1 and inner() == 2, "coroutines of its own work")
