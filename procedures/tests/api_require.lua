test { duration = "10m", expect = "pass", expect_checks = { failed = 0 } }
-- require() loads procedures/lib/NAME.lua once, in its own strict environment.
local plan = require("plan")
check(type(plan) == "table" and type(plan.compute) == "function", "require(\"plan\") returns the library")
check(require("plan") == plan, "require caches its result")
local ok, err = pcall(require, "../secrets")
check(not ok and err:find("not a library name", 1, true), "a path is not a library name: %s", tostring(err))
ok, err = pcall(require, "nothere")
check(not ok and err:find("no library 'nothere'", 1, true), "a missing library is an error")
local day = plan.compute(now(), now() + 86400)
check(#day.pairs == 48 and #day.nodes == 2, "a day has 48 pivot pairs and 2 node crossings (%d, %d)", #day.pairs, #day.nodes)
