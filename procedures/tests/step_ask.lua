test { duration = "10m", answers = { ["step:probe"] = "skip" }, expect = "fail", expect_checks = { failed = 1 },
       expect_state = "finished", expect_events = { "skip (given by --answer)" } }
-- on_fail = "ask": the operator chooses abort, skip or retry (headless: from --answer).
step("probe", function() error("probe failed") end, { on_fail = "ask" })
log("skipped the probe")
