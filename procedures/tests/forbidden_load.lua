test { expect = "error", expect_error = "forbidden_load.lua:3: 'load' is not available in a procedure (sandbox)" }
-- No compiling code at run time (and never bytecode).
local f = load("return 1")
