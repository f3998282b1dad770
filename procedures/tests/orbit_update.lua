test { duration = "10m", expect = "pass", expect_checks = { passed = 3, failed = 0 } }
-- orbit.update(path) replaces the ground's orbit knowledge from a CCSDS OPM (issue 13); a bad
-- file is an error naming it. The truth orbit never changes.
local before = orbit.elements(0)
local ok, err = pcall(orbit.update, "no_such.opm")
check(not ok and tostring(err):find("cannot open") ~= nil, "a missing OPM is refused: %s", tostring(err))
ok, err = pcall(orbit.update, "file.txt")
check(not ok and tostring(err):find(".opm", 1, true) ~= nil, "only .opm files: %s", tostring(err))
-- An OPM of the same satellite at its slot (the scenario's slot holds for knowledge too).
log("%s", orbit.update("orbits/koreasat_116e_i005.opm"))
local after = orbit.elements(0)
check(math.abs(after.i_deg - 0.05) < 1e-6, "knowledge now i = %.4f deg (was %.4f)", after.i_deg, before.i_deg)
