test { duration = "10m", expect = "pass", expect_events = { "api_log: value 42 at 00:00:00", "api_log: a\t1\ttrue" } }
-- log() formats like string.format; print() is log() of its arguments.
log("value %d at %s", 42, fmt_time())
print("a", 1, true)
