-- Fixture: load() accepts source text only; precompiled chunks are refused.
local chunk = string.dump(function() return 1 end)
local f = assert(load(chunk))
return { extends = "../../../procedures/scenarios/koreasat_i2", seed = f() }
