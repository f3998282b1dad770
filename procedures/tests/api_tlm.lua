test { duration = "2h", expect = "pass", expect_checks = { failed = 0 } }
-- Telemetry: the latest value, window statistics, values in the past, the channel list;
-- truth is not readable without the instructor view.
wait(600)
local yaw = tlm("yaw_est_deg")
check(type(yaw) == "number" and yaw == tlm.get("yaw_est_deg"), "tlm(name) and tlm.get(name) agree")
check(tlm.time() == now(), "the latest frame is now (%.1f)", tlm.time())
local s = tlm.stats("pitch_est_err_deg", 300)
check(s.count == 151, "a 300-s window holds 151 frames at 2 s (got %d)", s.count)
check(s.max_abs >= s.rms and s.rms >= math.abs(s.mean) and s.max >= s.min, "max_abs >= rms >= |mean|, max >= min")
check(tlm.max_abs("pitch_est_err_deg", 300) == s.max_abs and tlm.rms("pitch_est_err_deg", 300) == s.rms
      and tlm.mean("pitch_est_err_deg", 300) == s.mean and tlm.min("pitch_est_err_deg", 300) == s.min
      and tlm.max("pitch_est_err_deg", 300) == s.max, "the one-number forms equal the table's")
check(tlm.at("t_s", 100.5) == 100, "tlm.at gives the frame at or before the time")
local names = table.concat(tlm.channels(), " ")
check(names:find("yaw_est_err_deg", 1, true) and not names:find("yaw_err_deg", 1, true),
      "the operator's channel list has estimates and no truth")
local ok, err = pcall(tlm, "yaw_deg")
check(not ok and err:find("truth channel", 1, true), "truth is refused to operators: %s", tostring(err))
ok, err = pcall(truth, "yaw_deg")
check(not ok and err:find("instructor", 1, true), "truth() is refused to operators")
ok, err = pcall(tlm, "no_such_channel")
check(not ok and err:find("unknown telemetry channel", 1, true), "an unknown channel is an error")
