-- Fixture: a runtime error on line 4 (IN_LB is not defined; IN_LBF is).
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  spacecraft = { inertia_kgm2 = { Ix = 16533 * IN_LB } },
}
