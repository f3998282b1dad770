-- The default case flown on the secular orbit (issue 13): the Sun's and the Moon's averaged
-- torques and J2 turn the inclination vector, the Earth's triaxiality drifts the slot
-- longitude inside a ±0.05° east–west station-keeping box (sim/secular_orbit.hpp). Truth
-- and ground propagate the same model, the ground from its knowledge's epoch. The elements
-- are EME2000 (as an OPM gives them); the reference attitudes are taken about the mean
-- equator of date, so the inclination the run shows from day 1 is the one of date
-- (1.98° at this epoch, falling for about 1.7 years: `tiltops forecast`).
-- Run it with the daily plan for months: tiltops run --scenario koreasat_secular
-- --duration 1y procedures/daily_plan.lua
return {
  extends = "koreasat_i2",
  name = "koreasat_secular",
  description = "KOREASAT i = 2 deg on the secular orbit (Sun, Moon, J2, triaxiality)",
  duration = "60d",
  orbit = { model = "secular" },
}
