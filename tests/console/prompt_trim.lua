-- The procedure of the console end-to-end test's prompt (e2e_console.sh, section 8): it asks
-- at once; the operator answers in the dialog after some simulated time (`answer trim ...`
-- in operator.txt); then it trims the pivot by the answer. A headless replay of operator.txt
-- waits for that line, so the trim happens at the same instant.
local a = ask("trim", "Trim the pivot by (deg)?", "0.05", { choices = { "0.05", "-0.05" } })
log("trim %s at %s", a, fmt_time(now()))
local c = assert(cmd.pivot_step{deg = tonumber(a), why = "operator trim"})
log("trim %s", c:wait(300))
wait(3600)
