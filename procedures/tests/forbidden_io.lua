test { expect = "error", expect_error = "forbidden_io.lua:3: 'io' is not available in a procedure (sandbox)" }
-- No files: io does not exist in a procedure.
local f = io.open("/etc/passwd")
