// Google Benchmark: what a simulated day costs.
//   TruthOneDay        the truth simulator alone (CVODE, onboard pitch loop, no ground
//                      loop): issue target well under 0.1 s per day
//   GroundLoopFourDays the paper's Fig. 9 run: truth + EKF every 2 s + pitch 20 s + torquer
//                      16 s + pivot pairs every 30 min, in memory (target < 1 s)
//   HeadlessFourDays   the same through `tiltops run`'s executor, writing the run folder
// Run: build/tests/tiltops_benchmarks  (add --benchmark_repetitions=5 for spread)
#include <benchmark/benchmark.h>

#include <filesystem>
#include <sstream>

#include "control/session.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace tiltops;

sim::Scenario Default() { return scripting::LoadScenarioFile(scripting::DefaultScenarioPath()); }

void TruthOneDay(benchmark::State& state) {
  const sim::Scenario s = Default();
  for (auto _ : state) {
    sim::Simulator sim(s);
    for (double t = 2.0; t <= 86400.0; t += 2.0) {  // sampled at the telemetry rate
      sim.AdvanceTo(t);
      benchmark::DoNotOptimize(sim.SampleTelemetry());
    }
  }
  state.counters["sim_days_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(TruthOneDay)->Unit(benchmark::kMillisecond);

void GroundLoopFourDays(benchmark::State& state) {
  const sim::Scenario s = scripting::LoadScenarioFile(scripting::ProceduresDir() + "/scenarios/paper_fig9.lua");
  for (auto _ : state) {
    control::Session session(s);
    benchmark::DoNotOptimize(session.AdvanceTo(4 * 86400.0));
  }
}
BENCHMARK(GroundLoopFourDays)->Unit(benchmark::kMillisecond);

void HeadlessFourDays(benchmark::State& state) {
  const std::string out = (std::filesystem::temp_directory_path() / "tiltops-bench-run").string();
  scripting::RunOptions o;
  o.scenario_path = scripting::ProceduresDir() + "/scenarios/paper_fig9.lua";
  o.duration_s = 4 * 86400.0;
  o.out_dir = out;
  std::ostringstream log;
  for (auto _ : state) benchmark::DoNotOptimize(scripting::RunHeadless(o, log));
  std::filesystem::remove_all(out);
}
BENCHMARK(HeadlessFourDays)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
