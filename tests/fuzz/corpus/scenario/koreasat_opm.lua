-- The default KOREASAT case with its orbit from flight dynamics: a CCSDS OPM (KVN) for
-- KOREASAT 1 at the 116° E slot, 2026-03-20, i = 2°, node 235.28° (EME2000).
return {
  extends = "koreasat_i2",
  name = "koreasat_opm",
  description = "KOREASAT F1, i = 2 deg, orbit from procedures/orbits/koreasat_116e.opm",
  orbit = { opm = "../orbits/koreasat_116e.opm" },
}
