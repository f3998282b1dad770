-- Fixture: e >= 1 is not a closed orbit.
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  orbit = { e = 1.0 },
}
