// `tiltops forecast`: the end-of-inclined-orbit-life forecast (control/forecast.hpp) of a
// scenario, as a CSV, a one-line verdict and a gnuplot plot.
#pragma once

namespace tiltops::cli {

// argv[1] is "forecast". Returns 0 (forecast written; the verdict may be "infeasible"),
// 2 for bad input.
int RunForecastCommand(int argc, char** argv);

}  // namespace tiltops::cli
