test { duration = "10m", expect = "pass", expect_checks = { failed = 0 } }
-- Files in the run folder only (the gtest reads them back); nothing outside it.
output.write("notes.txt", "first line\n")
output.append("notes.txt", "second line\n")
for _, name in ipairs({ "../escape.txt", "/tmp/escape.txt", "sub/escape.txt", ".hidden", "telemetry.csv" }) do
  local ok, err = pcall(output.write, name, "x")
  check(not ok, "output.write(%q) is refused: %s", name, tostring(err))
end
