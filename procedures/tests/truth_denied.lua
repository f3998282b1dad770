test { expect = "error", expect_error = "truth_denied.lua:3: tlm: 'yaw_deg' is a truth channel" }
-- Operators never see truth: the estimate is what a procedure works with.
local yaw = tlm("yaw_deg")
