test { expect = "error", expect_error = "forbidden_os.lua:3: 'os' is not available in a procedure (sandbox)" }
-- No processes: os does not exist in a procedure.
os.execute("touch /tmp/tiltops-should-not-exist")
