test { duration = "1h", expect = "fail", expect_state = "aborted", expect_error = "aborted: pivot +0.30 deg beyond" }
-- A watchdog may abort the procedure: it stops at once, aborted, with the reason.
watchdog(function()
  if tlm("pivot_deg") > 0.2 then abort("pivot %+.2f deg beyond the test's 0.2 deg", tlm("pivot_deg")) end
end)
assert(cmd.pivot_step{deg = 0.3})
wait(600)
error("not reached")
