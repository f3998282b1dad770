test { procedure = "../daily_plan.lua", duration = "1h", expect = "fail", expect_state = "failed",
       scenario = { extends = "koreasat_i2", name = "koreasat_i4", orbit = { i_deg = 4.0 } },
       expect_error = { "precondition not met: predicted pivot excursion", "beyond its limit +-4.00 deg (i = 4.00 deg" } }
-- At i = 4 deg the pivot would need about +-4.7 deg against its 4-deg travel: the plan
-- refuses to start and says why (nothing is commanded).
