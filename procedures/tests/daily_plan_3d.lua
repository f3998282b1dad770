test { procedure = "../daily_plan.lua", duration = "3d", expect = "pass", expect_state = "finished",
       expect_checks = { failed = 0 },
       expect_events = { "PASS day 3: roll tracking max", "PASS day 3: pitch tracking rms", "PASS day 3: yaw tracking max",
                         "day 1: 48 pairs executed", "day 3: 48 pairs executed" } }
-- The inclined-orbit daily plan over 3 days on the default scenario passes its own pointing
-- checks (the last day, after the scenario's settling time).
