-- Fixture: a misspelt field (tua_s for tau_s).
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  control = { pivot = { tua_s = 12.0 } },
}
