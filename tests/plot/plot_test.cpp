// Facts about plot/plot.cpp: a run folder becomes the paper's figures as real PNGs,
// columns are found by header name, missing columns skip a figure with a warning, bad
// input is std::invalid_argument naming the folder, and Fig. 8 covers the first 2 h.
#include "plot/plot.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tiltops::plot {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;

constexpr const char* kTelemetryHeader =
    "t_s,t_node_s,roll_deg,pitch_deg,yaw_deg,roll_meas_deg,pitch_meas_deg,roll_est_deg,pitch_est_deg,yaw_est_deg,"
    "roll_ref_deg,pitch_ref_deg,yaw_ref_deg,roll_err_deg,pitch_err_deg,yaw_err_deg,roll_est_err_deg,"
    "pitch_est_err_deg,yaw_est_err_deg,roll_ekf_err_deg,pitch_ekf_err_deg,yaw_ekf_err_deg,roll_sigma_deg,"
    "pitch_sigma_deg,yaw_sigma_deg,h_Nms,h_meas_Nms,h_est_Nms,h_sigma_Nms,wheel_torque_Nm,pivot_deg,"
    "pivot_rate_deg_s,torquer,nis";

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

bool IsEstimatorColumn(const std::string& name) {
  for (const char* tag : {"_est_", "_ekf_", "_sigma_"}) {
    if (name.find(tag) != std::string::npos) return true;
  }
  return name == "nis";
}

// A synthetic 2-s telemetry stream: a 3-h "orbit" so the sinusoids show, decaying
// initial errors (φ 0.5°, ψ −0.3°, θ 0.05°, as in the paper's Fig. 8 run), pivot steps
// every 30 min, torquer polarity switching.
std::map<std::string, double> Frame(double t) {
  const double w = 2.0 * kPi / 10800.0;
  const double decay = std::exp(-t / 1500.0);
  std::map<std::string, double> v;
  v["t_s"] = t;
  v["t_node_s"] = std::fmod(t + 2000.0, 10800.0);
  v["roll_ref_deg"] = -0.3 * std::sin(w * t);
  v["pitch_ref_deg"] = 0.004 * std::sin(2.0 * w * t);
  v["yaw_ref_deg"] = -2.0 * std::cos(w * t);
  v["roll_deg"] = v["roll_ref_deg"] + 0.5 * decay * std::cos(2.0 * kPi * t / 220.0) + 0.02 * std::sin(7 * w * t);
  v["pitch_deg"] = v["pitch_ref_deg"] + 0.05 * decay;
  v["yaw_deg"] = 0.6 * v["yaw_ref_deg"] - 0.3 * decay;
  v["roll_meas_deg"] = v["roll_deg"] + 0.016 * std::sin(1.7 * t);
  v["pitch_meas_deg"] = v["pitch_deg"] + 0.016 * std::sin(2.3 * t);
  const double est_decay = std::exp(-t / 600.0), yaw_decay = std::exp(-t / 3000.0);
  v["roll_ekf_err_deg"] = -0.5 * est_decay * std::cos(2.0 * kPi * t / 220.0) + 0.003 * std::sin(1.3 * t);
  v["pitch_ekf_err_deg"] = -0.05 * est_decay + 0.002 * std::sin(1.1 * t);
  v["yaw_ekf_err_deg"] = 0.3 * yaw_decay * std::cos(2.0 * kPi * t / 4000.0);
  v["roll_sigma_deg"] = 0.01 + 0.3 * est_decay;
  v["pitch_sigma_deg"] = 0.005 + 0.05 * est_decay;
  v["yaw_sigma_deg"] = 0.02 + 0.2 * yaw_decay;
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    const std::string a = axis;
    v[a + "_est_deg"] = v[a + "_deg"] + v[a + "_ekf_err_deg"];
    v[a + "_err_deg"] = v[a + "_deg"] - v[a + "_ref_deg"];
    v[a + "_est_err_deg"] = v[a + "_est_deg"] - v[a + "_ref_deg"];
  }
  v["h_Nms"] = 53.67 + 0.2 * std::sin(2.0 * w * t);
  v["h_meas_Nms"] = v["h_Nms"] + 0.1 * std::sin(3.1 * t);
  v["h_est_Nms"] = v["h_Nms"] + 0.01;
  v["h_sigma_Nms"] = 0.05;
  v["wheel_torque_Nm"] = 0.4 * w * 0.2 * std::cos(2.0 * w * t);
  v["pivot_deg"] = 0.05 * std::floor(t / 1800.0) * (std::fmod(t, 1800.0) > 100.0 ? 1.0 : 0.5);
  v["pivot_rate_deg_s"] = std::fmod(t, 1800.0) < 20.0 ? 0.001 : 0.0;
  v["torquer"] = std::sin(w * t) > 0.3 ? 1.0 : (std::sin(w * t) < -0.3 ? -1.0 : 0.0);
  v["nis"] = 1.0 + 0.5 * std::sin(0.9 * t);
  return v;
}

enum class Estimator { kOn, kNoColumns, kAllNan };

void WriteTelemetry(const fs::path& path, int rows, Estimator estimator) {
  std::vector<std::string> columns;
  for (const std::string& c : Split(kTelemetryHeader)) {
    if (estimator != Estimator::kNoColumns || !IsEstimatorColumn(c)) columns.push_back(c);
  }
  std::ofstream out(path);
  for (size_t i = 0; i < columns.size(); ++i) out << (i > 0 ? "," : "") << columns[i];
  out << "\n";
  for (int k = 0; k < rows; ++k) {
    const std::map<std::string, double> v = Frame(2.0 * k);
    for (size_t i = 0; i < columns.size(); ++i) {
      out << (i > 0 ? "," : "");
      if (estimator == Estimator::kAllNan && IsEstimatorColumn(columns[i])) {
        out << "nan";  // as the recorder writes a channel with no value
      } else {
        out << v.at(columns[i]);
      }
    }
    out << "\n";
  }
}

// reference.csv as `tiltops reference` writes it: paper, small-angle and geometric variants.
void WriteReference(const fs::path& path, int rows) {
  std::ofstream out(path);
  out << "t_s,t_node_s,roll_ref_deg,pitch_ref_deg,yaw_ref_deg,roll_ref_small_deg,pitch_ref_small_deg,"
         "yaw_ref_small_deg,roll_ref_geo_deg,pitch_ref_geo_deg,yaw_ref_geo_deg\n";
  const double w = 2.0 * kPi / 86164.0905;
  for (int k = 0; k < rows; ++k) {
    const double t = 60.0 * k, s = std::sin(w * t), c = std::cos(w * t), s2 = std::sin(2.0 * w * t);
    out << t << "," << t << "," << -0.3 * s << "," << 0.0041 * s2 << "," << -2.0 * c << "," << -0.3 * s << ","
        << 0.004 * s2 << "," << -2.0 * c << "," << -0.301 * s << "," << 0.0042 * s2 << "," << -1.99 * c << "\n";
  }
}

void WriteCommands(const fs::path& path) {
  std::ofstream out(path);
  out << "id,kind,source,origin,state,t_created_s,t_tag_s,t_armed_s,t_sent_s,t_executed_s,t_closed_s,unit,why\n"
      << "1,pivot_pair,plan,daily plan,executed,0.000,1800.000,1700.000,1790.000,1800.000,1800.000,deg/s,"
         "\"roll pointing, Eq. 30\"\n"
      << "2,torquer,ground_loop,auto,executed,0.000,16.000,nan,nan,16.000,16.000,polarity,x\n"
      << "3,pivot_pair,plan,daily plan,executed,0.000,3600.000,3500.000,3590.000,3600.000,3600.000,deg/s,y\n"
      << "4,pivot_pair,plan,daily plan,cancelled,0.000,5400.000,nan,nan,nan,5400.000,deg/s,z\n";
}

bool GnuplotOnPath() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

bool IsPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Contains(const std::vector<std::string>& items, const std::string& needle) {
  return std::any_of(items.begin(), items.end(),
                     [&needle](const std::string& s) { return s.find(needle) != std::string::npos; });
}

std::vector<std::string> Names(const PlotResult& r) {
  std::vector<std::string> names;
  for (const std::string& f : r.files) names.push_back(fs::path(f).filename().string());
  return names;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tiltops_plot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("TILTOPS_KEEP_PLOTS") == nullptr) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(PlotTest, FullRunMakesEveryFigureAsPng) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  WriteTelemetry(dir_ / "telemetry.csv", 5000, Estimator::kOn);  // 10,000 s: longer than Fig. 8's 2 h
  WriteReference(dir_ / "reference.csv", 2 * 1437);    // two sidereal days at 60 s
  WriteCommands(dir_ / "commands.csv");
  const PlotResult r = MakePlots(dir_.string());
  const std::vector<std::string> expected = {"fig2_reference.png", "fig5_attitude.png", "fig6_pivot.png",
                                             "fig8_estimation.png", "fig9_pointing.png", "wheel.png"};
  EXPECT_EQ(Names(r), expected);
  for (const std::string& f : r.files) {
    EXPECT_EQ(fs::path(f).parent_path(), dir_);
    EXPECT_TRUE(IsPng(f)) << f << " is not a PNG";
    EXPECT_GT(fs::file_size(f), 10000u) << f;
  }
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  const std::string script = Slurp(dir_ / "plots.gp");
  // Frames every 2 s from t = 0: rows 0..3600 lie within the first 2 h (t <= 7200 s).
  EXPECT_NE(script.find("last_fig8 = 3600"), std::string::npos);
  // Fig. 2 comes from reference.csv, with the geometric variant; two executed pivot pairs.
  EXPECT_NE(script.find("ref_roll_ref_geo_deg = 9"), std::string::npos);
  EXPECT_NE(script.find("$pivot_pairs << EOD\nt_executed_s\n1800\n3600\nEOD"), std::string::npos);
}

TEST_F(PlotTest, ColumnsAreFoundByNameNotPosition) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  // Same data with the columns reversed and an extra one in front.
  const std::vector<std::string> columns = Split(kTelemetryHeader);
  std::ofstream out(dir_ / "telemetry.csv");
  out << "extra";
  for (auto it = columns.rbegin(); it != columns.rend(); ++it) out << "," << *it;
  out << "\n";
  for (int k = 0; k < 2000; ++k) {
    const std::map<std::string, double> v = Frame(2.0 * k);
    out << 42;
    for (auto it = columns.rbegin(); it != columns.rend(); ++it) out << "," << v.at(*it);
    out << "\n";
  }
  out.close();
  const PlotResult r = MakePlots(dir_.string());
  EXPECT_EQ(r.files.size(), 6u);  // fig2 from telemetry's *_ref_deg
  const std::string script = Slurp(dir_ / "plots.gp");
  EXPECT_NE(script.find("tel_t_s = 35\n"), std::string::npos);
  EXPECT_NE(script.find("tel_roll_deg = 33\n"), std::string::npos);
}

TEST_F(PlotTest, NoCsvIsInvalidArgumentNamingTheFolder) {
  try {
    MakePlots(dir_.string());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "plot " + dir_.string() + ": no telemetry.csv or reference.csv found");
  }
  EXPECT_THROW(MakePlots((dir_ / "does_not_exist").string()), std::invalid_argument);
  std::ofstream(dir_ / "telemetry.csv").close();  // empty: no header
  EXPECT_THROW(MakePlots(dir_.string()), std::invalid_argument);
}

TEST_F(PlotTest, WithoutEstimatorColumnsFig2AndFig5AreMadeAndFig8IsSkipped) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  WriteTelemetry(dir_ / "telemetry.csv", 3000, Estimator::kNoColumns);
  const PlotResult r = MakePlots(dir_.string());
  const std::vector<std::string> names = Names(r);
  for (const char* f : {"fig2_reference.png", "fig5_attitude.png", "fig9_pointing.png"}) {
    EXPECT_TRUE(Contains(names, f)) << f;
  }
  EXPECT_FALSE(Contains(names, "fig8_estimation.png"));
  for (const std::string& f : r.files) EXPECT_TRUE(IsPng(f)) << f;
  EXPECT_TRUE(Contains(r.warnings, "fig8_estimation.png skipped")) << ::testing::PrintToString(r.warnings);
  EXPECT_FALSE(fs::exists(dir_ / "fig8_estimation.png"));
}

TEST_F(PlotTest, EstimatorColumnsWithOnlyNanSkipFig8InsteadOfFailingGnuplot) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  WriteTelemetry(dir_ / "telemetry.csv", 3000, Estimator::kAllNan);
  const PlotResult r = MakePlots(dir_.string());
  EXPECT_EQ(Names(r), (std::vector<std::string>{"fig2_reference.png", "fig5_attitude.png", "fig6_pivot.png",
                                                "fig9_pointing.png", "wheel.png"}));
  EXPECT_TRUE(Contains(r.warnings,
                       "fig8_estimation.png skipped: telemetry.csv lacks roll_ekf_err_deg (no finite value)"))
      << ::testing::PrintToString(r.warnings);
}

// Sets PATH for one test and restores it.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;

 private:
  std::string old_;
};

TEST_F(PlotTest, MissingOrFailingGnuplotIsRuntimeErrorWithItsOutput) {
  WriteTelemetry(dir_ / "telemetry.csv", 100, Estimator::kOn);
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  {
    ScopedPath path(bin.string());  // no gnuplot there
    try {
      MakePlots(dir_.string());
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
    }
  }
  {
    std::ofstream(bin / "gnuplot") << "#!/bin/sh\necho 'line 7: unknown terminal' >&2\nexit 3\n";
    fs::permissions(bin / "gnuplot", fs::perms::owner_all);
    ScopedPath path(bin.string());
    try {
      MakePlots(dir_.string());
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("exit status 3"), std::string::npos) << what;
      EXPECT_NE(what.find("line 7: unknown terminal"), std::string::npos) << what;
    }
  }
}

TEST_F(PlotTest, ReferenceOnlyMakesFig2AndSaysWhatIsMissing) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  WriteReference(dir_ / "reference.csv", 2 * 1437);
  const PlotResult r = MakePlots(dir_.string());
  ASSERT_EQ(Names(r), std::vector<std::string>{"fig2_reference.png"});
  EXPECT_TRUE(IsPng(r.files[0]));
  EXPECT_TRUE(Contains(r.warnings, "no telemetry.csv")) << ::testing::PrintToString(r.warnings);
}

// Issue 26: a run folder whose name holds shell syntax is data to gnuplot (single-quoted),
// never a command; one whose name holds a newline is refused naming it.
TEST_F(PlotTest, HostileFolderNamesRunNothingAndNewlinesAreRefused) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  const fs::path mark = dir_ / "pwned";
  for (const std::string& name : {"a `touch " + mark.string() + "` b", "c $(touch " + mark.string() + ") d",
                                  std::string("it's \"q\" \\ @x #y")}) {
    const fs::path run = dir_ / name;
    fs::create_directories(run);
    WriteTelemetry(run / "telemetry.csv", 600, Estimator::kOn);
    WriteReference(run / "reference.csv", 100);
    const PlotResult r = MakePlots(run.string());
    EXPECT_EQ(r.files.size(), 6u) << name;
    for (const std::string& f : r.files) EXPECT_TRUE(IsPng(f)) << f;
    EXPECT_FALSE(fs::exists(mark)) << name << ": a folder name ran a shell command";
  }
  const fs::path bad = dir_ / "new\nline";
  fs::create_directories(bad);
  WriteTelemetry(bad / "telemetry.csv", 600, Estimator::kOn);
  try {
    (void)MakePlots(bad.string());
    ADD_FAILURE() << "a folder with a newline was plotted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control character"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tiltops::plot
