test { duration = "1h", expect = "pass", expect_checks = { failed = 0 }, expect_events = { "watchdog 3 'hold at 20 min' armed" } }
-- Watchdogs run every telemetry frame (or every period_s) beside the procedure's body.
local frames, ticks = 0, 0
local w1 = watchdog(function() frames = frames + 1 end)
watchdog(function() ticks = ticks + 1 end, { period_s = 60, name = "minute" })
wait(600)
check(frames == 300, "a watchdog runs every frame (%d in 600 s)", frames)
check(ticks == 10, "a watchdog with period_s = 60 runs every minute (%d)", ticks)
check(watchdog.stop(w1) and not watchdog.stop(w1), "watchdog.stop(id)")
local f = frames
wait(100)
check(frames == f, "a stopped watchdog does not run")
local done = false
watchdog(function()
  if not done and now() >= 1200 then
    hold("pivot")
    done = true
  end
end, { name = "hold at 20 min" })
wait_until(1300)
check(held("pivot"), "the watchdog held the pivot axis")
release("pivot")
