test { duration = "10m", answers = { days = 2, label = "x", flag = "no" }, expect = "pass", expect_checks = { failed = 0 } }
-- Procedure parameters from --answer NAME=VALUE, typed like their default.
check(param("days", 0) == 2 and math.type(param("days", 0)) == "integer", "a number parameter")
check(param("label", "y") == "x", "a string parameter")
check(param("flag", true) == false, "a yes/no parameter")
check(param("missing", 7) == 7, "the default when not given")
