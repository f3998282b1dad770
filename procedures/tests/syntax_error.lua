test { expect = "error", expect_error = ":3: unexpected symbol near '='",
       procedure_source = "-- a procedure with a syntax error on line 3\nlog('never runs')\nlocal x = = 1\n" }
-- The runner writes procedure_source to a file and runs it: loading fails with file:line.
