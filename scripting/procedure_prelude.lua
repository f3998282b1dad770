-- The procedure API in Lua over the C primitives of api_prelude.cpp (embedded at build time; line 1 of "[procedure api]").
local api, P = ...
local raw_pcall, raw_xpcall, raw_resume = pcall, xpcall, coroutine.resume
local rethrow, traceback = P.rethrow, P.traceback
local type, tostring, select, error = type, tostring, select, error
local pack, unpack, format = table.pack, table.unpack, string.format

-- No finalizers: the sandbox's setmetatable refuses __gc (scripting/sandbox.cpp).

-- The docs of what the prelude defines, beside each definition: `tiltops help api` reads the
-- list the prelude returns (scripting/api_docs.cpp), and a test holds it to the names defined.
local DOC = {}
local function doc(name, args, text) DOC[#DOC + 1] = { name = name, args = args, doc = text } end

-- A pcall cannot keep a stopped procedure running (require_that, abort, endless loop).
doc("pcall", "(f, ...)", "Lua's pcall, except that a stopped procedure (require_that, abort, an endless loop) stays stopped.")
doc("xpcall", "(f, handler, ...)", "Lua's xpcall, with pcall's exception.")
api.pcall = function(f, ...) return rethrow(raw_pcall(f, ...)) end
api.xpcall = function(f, h, ...) return rethrow(raw_xpcall(f, h, ...)) end
local co = {}
for k, v in pairs(coroutine) do co[k] = v end
local raw_close, is_engines = coroutine.close, P.is_engines
co.resume = function(c, ...)
  if is_engines(c) then error("coroutine.resume: the session resumes the procedure itself", 2) end
  return rethrow(raw_resume(c, ...))
end
co.close = function(c)
  if is_engines(c) then error("coroutine.close: the procedure cannot close itself (use abort())", 2) end
  return raw_close(c)
end
doc("coroutine", "", "Lua's coroutine library; `resume` re-raises a stop (as pcall) and neither `resume` nor `close` "
    .. "takes the procedure's own coroutine (the session resumes it; use abort() to stop).")
api.coroutine = co

local ON_FAIL = { abort = true, continue = true, retry = true, ask = true }
local MAX_RETRIES = 100  -- a step retried more often is a loop, not a recovery
local floor = math.floor

-- step(name, fn [, {on_fail = "abort"|"continue"|"retry"|"ask", retries = N}])
-- SPELL's per-step failure options: abort the procedure (default), record a failed check and
-- continue, retry up to N times, or ask the operator (abort, skip or retry).
doc("step", "(name, fn [, {on_fail = \"abort\"|\"continue\"|\"retry\"|\"ask\", retries = N}])",
    "Runs `fn` as a named step (the console shows it; the summary lists each step's outcome). Returns true and "
    .. "fn's results, or `false, error` when a failure was continued. On a failure (SPELL's options): `abort` "
    .. "(default) stops the procedure with the error; `continue` records a failed check and goes on; `retry` "
    .. "runs it again, `retries` times (default 1; an integer 0-100), then aborts; `ask` asks the operator "
    .. "(`step:NAME`: abort, skip or retry; headless from `--answer step:NAME=skip`).")
api.step = function(name, fn, opts)
  if type(name) ~= "string" or name == "" then error("step: the name must be a non-empty string", 2) end
  if type(fn) ~= "function" then error("step '" .. name .. "': the body must be a function", 2) end
  opts = opts or {}
  local on_fail = opts.on_fail or "abort"
  if not ON_FAIL[on_fail] then
    error("step '" .. name .. "': on_fail must be abort, continue, retry or ask, got " .. tostring(on_fail), 2)
  end
  local retries = opts.retries or (on_fail == "retry" and 1 or 0)
  if type(retries) ~= "number" or retries ~= floor(retries) or retries < 0 or retries > MAX_RETRIES then
    error(format("step '%s': retries must be an integer from 0 to %d, got %s", name, MAX_RETRIES, tostring(opts.retries)), 2)
  end
  local index = P.step_begin(name)
  local attempt = 0
  while true do
    local r = pack(raw_xpcall(fn, traceback))
    if r[1] then
      -- false when a check failed inside it (the step is ✗ then, issue 29)
      return P.step_end(index, true), unpack(r, 2, r.n)
    end
    local err = r[2]
    rethrow()  -- a stop is not a step failure to recover from
    attempt = attempt + 1
    local choice = on_fail
    if on_fail == "retry" then
      choice = attempt <= retries and "retry" or "abort"
    elseif on_fail == "ask" then
      choice = api.ask("step:" .. name, format("step '%s' failed: %s. abort, skip or retry?", name, tostring(err)),
                       "abort", { choices = { "abort", "skip", "retry" } })
      if choice == "retry" and attempt > (opts.retries or 3) then choice = "abort" end
    end
    if choice == "retry" then
      P.log(format("step '%s' failed (%s): retrying (%d)", name, tostring(err), attempt))
    elseif choice == "continue" or choice == "skip" then
      P.step_end(index, false, tostring(err), true)
      return false, err
    else
      P.step_end(index, false, tostring(err))
      P.raise(err)
    end
  end
end

-- precondition(text, cond [, wait_s]): cond is a value or a function; with wait_s the
-- function may take that long to hold. Not met: the procedure stops before it runs.
doc("precondition", "(text, cond [, wait_s])",
    "PLUTO's precondition: `cond` is a value or a function (given up to `wait_s` seconds to hold). When it does "
    .. "not hold the procedure stops, `failed`, with \"precondition not met: TEXT\" (exit 1).")
api.precondition = function(text, cond, wait_s)
  if type(text) ~= "string" then error("precondition: the first argument is its text", 2) end
  local ok
  if type(cond) == "function" then
    if wait_s then ok = api.wait_for(cond, wait_s, text) else ok = cond() and true or false end
  else
    ok = cond and true or false
  end
  P.precondition_result(text, ok)
  return true
end

-- wait_check(pred, timeout_s, text, ...): COSMOS' wait_check: waits for pred and records
-- whether it held in time as a check. Returns whether it held.
doc("wait_check", "(pred, timeout_s, text, ...)",
    "COSMOS' wait_check: `wait_for(pred, timeout_s, text)` and a check of whether it held in time; returns it.")
api.wait_check = function(pred, timeout, text, ...)
  if type(text) ~= "string" then error("wait_check: the third argument is the check's text", 2) end
  local msg = select("#", ...) > 0 and format(text, ...) or text
  local held = api.wait_for(pred, timeout, msg)
  return api.check(held, msg)
end

return DOC
