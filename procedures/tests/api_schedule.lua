test { duration = "3h", expect = "pass", expect_checks = { failed = 0 } }
-- The schedule: time-tagged plan commands, listed, looked up, cancelled, followed.
cmd.pivot_schedule("off")   -- this test plans its own pairs
local t0 = now()
local a = assert(schedule.at(t0 + 1800, "pivot_pair", { closed_loop = true, why = "slot A" }))
local b = assert(schedule.at("+01:00:00", "pivot_pair", {}))
local c = assert(schedule.at(t0 + 5400, "torquer", { polarity = 0 }))
check(a.source == "plan" and a.state == "planned" and a.why == "slot A", "schedule.at makes a planned plan command")
check(b.t_tag == t0 + 3600, "schedule.at takes a time tag (+01:00:00 -> %.0f)", b.t_tag)

local pairs_ = schedule.list{ kind = "pivot_pair", source = "plan" }
check(#pairs_ == 2 and pairs_[1] == a and pairs_[2] == b, "schedule.list filters by kind and source, in time order (%d)", #pairs_)
check(#schedule.list{ source = "plan", open = true } == 3, "schedule.list{open = true}")
check(#schedule.list{ source = "plan", from = t0 + 3000, to = t0 + 4000 } == 1, "schedule.list{from, to}")
check(schedule.get(a.id) == a and schedule.get(999999) == nil, "schedule.get(id)")
check(schedule.next("pivot_pair") == a, "schedule.next(kind) is the soonest open one")
check(schedule.state(b) == "planned", "schedule.state(handle)")

local ok = schedule.cancel(b, "not needed")
local state, reason = schedule.state(b.id)
check(ok and state == "cancelled" and reason:find("not needed", 1, true), "schedule.cancel: %s (%s)", state, reason)
local again, why = schedule.cancel(b)
check(not again and why:find("already", 1, true), "a closed command cannot be cancelled again: %s", why)
check(c:cancel(), "handle:cancel()")

wait_until(t0 + 1800 + 1)
check(a.state == "executed" and a.final ~= nil and a.planned ~= nil,
      "the pair ran: planned %+.5f deg/s, final %+.5f deg/s", a.planned or 0, a.final or 0)

local bad, err = pcall(schedule.at, now() + 60, "pivot_jump", {})
check(not bad and err:find("unknown command 'pivot_jump'", 1, true), "an unknown command name is an error")
local r, msg, h = schedule.at(now() - 100, "pivot_step", { deg = 0.1 })
check(r == nil and msg:find("in the past", 1, true) and h.state == "rejected",
      "a time tag in the past is rejected and logged: %s", tostring(msg))
