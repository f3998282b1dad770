-- Fixture: several independent mistakes, all reported at once.
return {
  extends = "../../../procedures/scenarios/koreasat_i2",
  spacecraft = {
    inertia_kgm2 = { Iz = 5000 },                  -- > Ix + Iy: no such rigid body
    wheel = { h_min_Nms = 60 },                    -- above h_nominal
    pivot = { max_deg = 95 },                      -- not in (0, 90)
  },
  orbit = { a_km = 6000, epoch_utc = "2026-02-30T00:00:00Z" },
  environment = { magnetic_model = "tilted-dipole" },
  control = { feedback = "truht", pivot = { tau_s = 1000 } },
  duration = "4 days",
}
