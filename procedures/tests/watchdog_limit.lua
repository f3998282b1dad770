test { duration = "1h", expect = "error", expect_state = "failed",
       expect_error = { "watchdog: at most 64 watchdogs at a time" } }
-- A watchdog that arms another each frame is bounded: one armed during a frame first runs
-- at the next frame, and there are at most 64 at a time.
local function again() watchdog(again) end
watchdog(again)
wait(600)
