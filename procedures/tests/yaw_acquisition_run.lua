test { procedure = "../yaw_acquisition.lua", duration = "2d", expect = "pass", expect_state = "finished",
       expect_checks = { failed = 0 }, expect_events = { "yaw acquired at" } }
-- Yaw acquisition from the paper's initial state: the procedure's own torquer logic drives
-- the estimated yaw onto its reference, then hands the torquer back.
