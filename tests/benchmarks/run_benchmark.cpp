// Google Benchmark: what a simulated day costs (issue 10 targets in brackets).
//   TruthOneDay        the truth simulator alone (CVODE, onboard pitch loop, no ground
//                      loop) [<= 30 ms]
//   EkfStep            one 2-s EKF frame (predict + update) [<= 0.6 us]
//   EkfJacobian / EkfJacobianAd   the written-out Jacobian and its AD oracle
//   ReferencePaperAt   one paper-reference evaluation (a Kepler solve; cached per instant)
//   GroundLoopFourDays the paper's Fig. 9 run: truth + EKF every 2 s + pitch 20 s + torquer
//                      16 s + pivot pairs every 30 min, in memory
//   HeadlessFourDays   the same through `tiltops run`'s executor, writing the run folder
//                      [<= 0.5 s]; reports peak RSS
//   GroundLoopThreeDays / DailyPlanThreeDays  the Lua layer's cost: the plan within 1.5x
//                      the ground loop alone (was a wall-clock unit test)
// Run: build/tests/tiltops_benchmarks  (add --benchmark_repetitions=5 for spread)
#include <benchmark/benchmark.h>

#include <filesystem>
#include <malloc.h>
#include <vector>
#include <sstream>

#include "control/ekf.hpp"
#include "control/peak_rss.hpp"
#include "control/reference.hpp"
#include "control/session.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/simulator.hpp"
#include "util/main_heap.hpp"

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

void EkfStep(benchmark::State& state) {
  const sim::Scenario s = scripting::LoadScenarioFile(scripting::ProceduresDir() + "/scenarios/paper_fig9.lua");
  sim::Simulator sim(s);
  const sim::Environment env(s, sim.model());
  control::Ekf ekf(s, sim.model(), env);
  // Frames of a real run, replayed in a loop (the filter keeps converging on them).
  std::vector<sim::TelemetryFrame> frames;
  for (double t = 2.0; t <= 2000.0; t += 2.0) {
    sim.AdvanceTo(t);
    frames.push_back(sim.SampleTelemetry());
  }
  size_t k = 0;
  double t_offset = 0.0;
  for (auto _ : state) {
    sim::TelemetryFrame f = frames[k];
    f.t_s += t_offset;
    ekf.ProcessFrame(f, sim.timeline());
    benchmark::DoNotOptimize(ekf.x());
    if (++k == frames.size()) {
      k = 0;
      t_offset += 2000.0;
    }
  }
}
BENCHMARK(EkfStep)->Unit(benchmark::kMicrosecond);

template <bool kAd>
void EkfJacobianBench(benchmark::State& state) {
  const sim::Scenario s = Default();
  const sim::RigidBodyModel m = sim::MakeRigidBodyModel(s);
  const sim::Environment env(s, m);
  const control::Ekf ekf(s, m, env);
  control::EkfVector x;
  x << 0.01, -0.02, 0.003, 2e-6, -3e-6, 7.29e-5, 53.5;
  sim::PiecewiseInputs u;
  u.torquer_polarity = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kAd ? ekf.CalcJacobianAd(x, u, 0.02) : ekf.CalcJacobian(x, u, 0.02));
  }
}
void EkfJacobian(benchmark::State& state) { EkfJacobianBench<false>(state); }
void EkfJacobianAd(benchmark::State& state) { EkfJacobianBench<true>(state); }
BENCHMARK(EkfJacobian)->Unit(benchmark::kNanosecond);
BENCHMARK(EkfJacobianAd)->Unit(benchmark::kNanosecond);

void ReferencePaperAt(benchmark::State& state) {
  const sim::Scenario s = Default();
  const control::ReferenceModel ref(s.orbit);
  double t = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(ref.PaperAt(t += 2.0));  // a new instant each time
}
BENCHMARK(ReferencePaperAt)->Unit(benchmark::kNanosecond);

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
  // The benchmark process's peak while this benchmark runs, not an earlier one's: what the
  // earlier benchmarks freed goes back to the kernel and the high-water mark starts again;
  // process_rss_before_MB is what stays resident from them and the binary. Successive runs in
  // one process also keep what their threads' arenas touched, so this is above one run's
  // own peak: `tiltops run` reports that (summary.json performance.peak_rss_MB).
  malloc_trim(0);
  control::ResetPeakRss();
  state.counters["process_rss_before_MB"] = control::CurrentRssMegabytes();
  for (auto _ : state) benchmark::DoNotOptimize(scripting::RunHeadless(o, log));
  std::filesystem::remove_all(out);
  state.counters["process_peak_rss_MB"] = control::PeakRssMegabytes();
}
BENCHMARK(HeadlessFourDays)->Unit(benchmark::kMillisecond);

void ThreeDays(benchmark::State& state, const std::string& procedure) {
  const std::string out = (std::filesystem::temp_directory_path() / "tiltops-bench-plan").string();
  scripting::RunOptions o;
  o.procedure_path = procedure;
  o.duration_s = 3 * 86400.0;
  o.out_dir = out;
  std::ostringstream log;
  for (auto _ : state) benchmark::DoNotOptimize(scripting::RunHeadless(o, log));
  std::filesystem::remove_all(out);
}
void GroundLoopThreeDays(benchmark::State& state) { ThreeDays(state, ""); }
void DailyPlanThreeDays(benchmark::State& state) { ThreeDays(state, scripting::ProceduresDir() + "/daily_plan.lua"); }
BENCHMARK(GroundLoopThreeDays)->Unit(benchmark::kMillisecond);
BENCHMARK(DailyPlanThreeDays)->Unit(benchmark::kMillisecond);

}  // namespace

// As `tiltops` does first (cli/main.cpp): the headless benchmarks run on the same heap.
int main(int argc, char** argv) {
  tiltops::util::PrepareMainHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
