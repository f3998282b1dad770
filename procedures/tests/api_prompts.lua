test { duration = "10m", answers = { target = "east", go = "yes" }, expect = "pass", expect_checks = { failed = 0 },
       expect_events = { "ask unset: Anything? -> default text (no answer given: took default)",
                         "confirm go: Go? -> yes (given by --answer)" } }
-- Prompts never block headless: the --answer for the key, else the default (logged).
check(ask("target", "Which station?", "west", { choices = { "east", "west" } }) == "east", "ask takes the --answer")
check(ask("unset", "Anything?", "default text") == "default text", "ask takes the default without an answer")
check(confirm("go", "Go?", false) == true, "confirm takes the --answer")
check(confirm("stop", "Stop?", false) == false, "confirm takes the default without an answer")
local ok, err = pcall(ask, "target", "Which?", "north", { choices = { "north", "south" } })
check(not ok and err:find("answer 'east' for target is not one of north, south", 1, true),
      "an answer that is not a choice is an error: %s", tostring(err))
