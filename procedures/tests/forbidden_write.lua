test { expect = "error", expect_error = "output.write: '../../escape.txt' is outside the run folder" }
-- output.write writes into the run folder only.
output.write("inside.txt", "fine")
output.write("../../escape.txt", "not fine")
