-- Fixture: a negative principal moment of inertia.
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  spacecraft = { inertia_kgm2 = { Ix = -1 } },
}
