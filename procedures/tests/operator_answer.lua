test { duration = "1h", operator_lines = "00:20:00 answer trim_deg -0.05\n", expect = "pass",
       expect_state = "finished", expect_checks = { failed = 0 },
       expect_events = { "ask trim_deg: Trim the pivot by (deg)? (default 0.05)",
                         "ask trim_deg: answered -0.05 by the operator",
                         "confirm more: More? -> no (no answer given: took default)" } }
-- A replayed console session: the operator file answers the prompt at 00:20:00, so the
-- procedure waits for that line as it waited for the operator in the console (the clock runs
-- on), and what it does after the answer happens then. A prompt the file does not answer
-- takes its default at once, as before.
local trim = ask("trim_deg", "Trim the pivot by (deg)?", "0.05", { choices = { "0.05", "-0.05" } })
check(now() == 1200, "answered at %s (the operator file's time)", fmt_time(now()))
check(trim == "-0.05", "the operator file's answer: %s", trim)
local c = assert(cmd.pivot_step{deg = tonumber(trim), why = "operator trim"})
check(c.t_created == 1200, "the trim is commanded at the answer's time: %s", fmt_time(c.t_created))
check(c:wait(120) == "executed" and math.abs(c.deg + 0.05) < 1e-9, "the trim executed: %+.3f deg", c.deg)
local t = now()
check(confirm("more", "More?", false) == false and now() == t, "an unanswered prompt takes its default at once")
