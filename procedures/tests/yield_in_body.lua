test { expect = "error", expect_error = "coroutine.yield() in the procedure body" }
-- The engine owns the procedure's coroutine: waits are wait(), wait_until(), wait_for().
coroutine.yield()
