test { expect = "fail", expect_state = "failed", expect_error = "require_that failed: inside a pcall" }
-- A stopped procedure stays stopped: pcall cannot catch require_that.
local ok = pcall(function() require_that(false, "inside a pcall") end)
error("not reached: pcall returned " .. tostring(ok))
