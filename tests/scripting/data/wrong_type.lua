-- Fixture: a number given as a string.
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  spacecraft = { inertia_kgm2 = { Ix = "1867.98" } },
}
