// The campaign folder, and runs as child processes (see campaign_runner.hpp).
//
// A child is fork + exec of /proc/self/exe `run ...` with its working directory in the run
// folder and stdout/stderr in log.txt: between fork and exec only async-signal-safe calls
// (chdir, open, dup2, execv, _exit), everything else prepared before the fork. The parent
// polls waitpid(WNOHANG) every few milliseconds, kills a child past its timeout with
// SIGKILL, takes its CPU time from wait4's rusage, and writes run.json only once the child is reaped: a run.json is never written
// for a run that did not end.
#include "campaign/campaign_runner.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "campaign/campaign_inputs.hpp"
#include "campaign/campaign_json.hpp"
#include "scripting/signal_guard.hpp"
#include "util/input_file.hpp"
#include "util/names.hpp"

namespace tiltops::campaign {

using namespace scripting;  // the Lua sandbox and the headless run this room drives
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr const char* kFormat = "tiltops-campaign 1";

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string ReadText(const std::string& path, const util::InputKind& kind = util::input::kRunRecord) {
  return util::ReadInputFile(path, kind);  // issue 26: the one reader
}

// Writes path.tmp, then renames it over path: a reader sees the old file or the new one.
void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
  }
}

Json ToJson(const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  return std::get<std::string>(v);
}

// What decides the runs' content: a folder may be resumed only by the same campaign.
Json Identity(const Json& m) {
  Json id;
  for (const char* k : {"scenario", "procedure", "duration", "answers", "runs", "telemetry_every", "journal"}) {
    id[k] = m.contains(k) ? m[k] : Json();
  }
  return id;
}

// The first difference between the input files recorded in a folder and those of the
// campaign now: a file whose text changed, one no longer read, one newly read.
std::string InputDifference(const Json& old_inputs, const Json& new_inputs) {
  if (!old_inputs.is_object()) return "its manifest records no input files (made by an older tiltops)";
  for (auto it = old_inputs.begin(); it != old_inputs.end(); ++it) {
    if (!new_inputs.contains(it.key())) return it.key() + " is no longer read by the campaign";
    if (new_inputs.at(it.key()) != it.value()) {
      return it.key() + " changed since the campaign was prepared (hash " + it.value().get<std::string>() + ", now " +
             new_inputs.at(it.key()).get<std::string>() + ")";
    }
  }
  for (auto it = new_inputs.begin(); it != new_inputs.end(); ++it) {
    if (!old_inputs.contains(it.key())) return it.key() + " is read now but was not when the campaign was prepared";
  }
  return {};
}

// Before any run starts: the files its runs read are those the manifest recorded.
void CheckInputsUnchanged(const std::string& dir, const Json& manifest) {
  const std::string why = manifest.contains("inputs") ? ChangedInput(manifest.at("inputs"))
                                                      : "its manifest records no input files (made by an older tiltops)";
  if (!why.empty()) {
    throw std::invalid_argument("campaign folder " + dir + ": refused to run: " + why +
                                "; its runs would mix two campaigns (restore the file, or give a new --out)");
  }
}

std::vector<std::string> ChildArguments(const Json& manifest) {
  std::vector<std::string> args{"run"};
  if (const std::string p = manifest.at("procedure").get<std::string>(); !p.empty()) args.push_back(p);
  for (const char* a : {"--scenario", "scenario.lua", "--out", ".", "--quiet"}) args.emplace_back(a);
  // A campaign reads summary.json: session.db (~10 % of a run's CPU) only when it asks.
  if (!manifest.value("journal", false)) args.emplace_back("--no-journal");
  if (const std::string every = manifest.value("telemetry_every", ""); !every.empty()) {
    args.emplace_back("--telemetry-every");
    args.push_back(every);
  }
  for (const Json& kv : manifest.at("answers")) {
    args.emplace_back("--answer");
    args.push_back(kv[0].get<std::string>() + "=" + kv[1].get<std::string>());
  }
  return args;
}

std::string ShellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:+,") == std::string::npos) return s;
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string Hostname() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

// A started child.
struct Child {
  pid_t pid = -1;
  std::string id;
  std::chrono::steady_clock::time_point start;
  double started_unix = 0.0;
  bool killed_for_timeout = false;
};

Child Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& run_dir, const std::string& id) {
  // Everything the child needs, prepared before the fork.
  std::vector<std::string> all{exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child changes to run_dir before it opens log.txt: both absolute.
  const std::string log = fs::absolute(run_dir).string() + "/log.txt";
  const std::string cwd = fs::absolute(run_dir).string();
  Child c;
  c.id = id;
  c.start = std::chrono::steady_clock::now();
  c.started_unix = UnixNow();
  std::fflush(nullptr);
  c.pid = fork();
  if (c.pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (c.pid == 0) {
    // The child: async-signal-safe calls only.
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (fd < 0 || null_fd < 0 || dup2(null_fd, 0) < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return c;
}

CampaignRunState Finish(const std::string& dir, const Child& c, int status, const struct rusage& usage) {
  CampaignRunState s;
  s.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  s.started_unix = c.started_unix;
  s.ended_unix = UnixNow();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  s.host = Hostname();
  if (c.killed_for_timeout) {
    s.state = "timeout";
    s.signal = SIGKILL;
  } else if (WIFSIGNALED(status)) {
    s.state = "crashed";
    s.signal = WTERMSIG(status);
  } else if (WIFEXITED(status)) {
    s.exit_code = WEXITSTATUS(status);
    s.state = s.exit_code == 0 || s.exit_code == 1 ? "done" : "error";
  }
  const std::string run_dir = RunDir(dir, c.id);
  if (s.state == "done") {
    // Ended: its summary.json must be whole and say pass or fail, else it is unreadable.
    try {
      const Json summary = ReadJsonObject(run_dir + "/summary.json");
      const JsonFields f(summary, run_dir + "/summary.json");
      s.result = f.String("result");
      if (s.result != "pass" && s.result != "fail") f.Fail("result", "\"pass\" or \"fail\" (the run exited 0 or 1)", &summary.at("result"));
    } catch (const std::invalid_argument& e) {
      s.state = "unreadable";
      s.problem = e.what();
    }
  }
  Json j = {{"id", c.id},         {"state", s.state},   {"exit_code", s.exit_code}, {"signal", s.signal},
            {"wall_s", s.wall_s}, {"cpu_s", s.cpu_s}, {"started_unix", s.started_unix}, {"ended_unix", s.ended_unix},
            {"result", s.result}, {"host", s.host}};
  if (!s.problem.empty()) j["problem"] = s.problem;
  WriteFileAtomic(run_dir + "/run.json", j.dump(2) + "\n");
  return s;
}

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  std::string buf;
  buf = fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

double CampaignTimeout(const Json& manifest, double override_s) {
  return override_s > 0.0 ? override_s : manifest.value("timeout_s", 0.0);
}

}  // namespace

bool NeedsRun(const CampaignRunState& s) { return s.state != "done"; }

std::string RunDir(const std::string& dir, const std::string& id) {
  util::CheckPlainName(id, "campaign " + dir + ": run id");  // issue 26: an id is a path component
  return dir + "/runs/" + id;
}

std::string CampaignDir(const std::string& dir) {
  if (dir.empty()) throw std::invalid_argument("campaign: an empty folder name");
  std::error_code ec;
  const fs::path a = fs::absolute(dir, ec);
  if (ec) throw std::invalid_argument("campaign folder " + dir + ": " + ec.message());
  std::string out = a.lexically_normal().string();
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

std::string SelfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot read /proc/self/exe: " + ec.message());
  return p.string();
}

Json MakeManifest(const Campaign& c, const std::vector<RunSpec>& runs) {
  Json m;
  m["format"] = kFormat;
  m["name"] = c.name;
  m["description"] = c.description;
  m["file"] = fs::absolute(c.file).lexically_normal().string();
  m["kind"] = c.monte_carlo ? "monte_carlo" : "sweep";
  m["scenario"] = c.scenario;
  m["procedure"] = c.procedure;
  m["duration"] = c.duration;
  m["timeout_s"] = c.timeout_s;
  m["telemetry_every"] = c.telemetry_every;
  m["journal"] = c.journal;
  m["answers"] = Json::array();
  for (const auto& [k, v] : c.answers) m["answers"].push_back({k, v});
  m["metrics"] = c.metrics;
  m["parameters"] = ParameterPaths(c);
  m["bands"] = c.bands;
  m["consistency"] = Json::array();
  for (const Consistency& k : c.consistency) m["consistency"].push_back({{"error", k.error}, {"sigma", k.sigma}});
  m["slurm"] = {{"partition", c.slurm.partition}, {"time", c.slurm.time}, {"mem", c.slurm.mem}, {"options", c.slurm.extra}};
  m["inputs"] = Json::object();
  for (const auto& [path, hash] : CampaignInputs(c)) m["inputs"][path] = hash;
  m["runs"] = Json::array();
  for (const RunSpec& r : runs) {
    Json params = Json::object();
    for (const auto& [p, v] : r.params) params[p] = ToJson(v);
    m["runs"].push_back({{"id", r.id}, {"index", r.index}, {"seed", r.has_seed ? Json(r.seed) : Json()}, {"params", params}});
  }
  return m;
}

Json ReadManifest(const std::string& dir_in) {
  const std::string dir = CampaignDir(dir_in);
  const std::string path = dir + "/campaign.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw std::invalid_argument("campaign folder " + dir + ": no campaign.json (not a campaign folder?)");
  }
  const Json m = ReadJsonObject(path);
  CheckManifest(m, path, kFormat);  // every field any reader uses: later reads cannot fail
  return m;
}

void PrepareCampaignDir(const std::string& dir_in, const Campaign& c, const std::vector<RunSpec>& runs) {
  if (runs.empty()) throw std::invalid_argument("campaign " + c.file + ": no runs to prepare");
  const std::string dir = CampaignDir(dir_in);
  const Json manifest = MakeManifest(c, runs);
  std::error_code ec;
  if (fs::exists(dir + "/campaign.json", ec)) {
    const Json old = ReadManifest(dir);
    if (Identity(old) != Identity(manifest)) {
      throw std::invalid_argument("campaign folder " + dir + " holds a different campaign (" + old.at("name").get<std::string>() +
                                  ": other runs, scenario, procedure or duration); give a new --out");
    }
    const std::string why = InputDifference(old.contains("inputs") ? old.at("inputs") : Json(), manifest.at("inputs"));
    if (!why.empty()) {
      throw std::invalid_argument("campaign folder " + dir + ": resume refused: " + why +
                                  "; its runs would mix two campaigns (restore the file, or give a new --out)");
    }
  }
  fs::create_directories(dir + "/runs", ec);
  if (ec) throw std::invalid_argument("cannot create campaign folder " + dir + ": " + ec.message());
  WriteFileAtomic(dir + "/campaign.json", manifest.dump(2) + "\n");
  WriteFileAtomic(dir + "/campaign.lua", ReadText(c.file, util::input::kCampaign));
  const std::string exe = SelfExecutable();
  std::string command;
  for (const std::string& a : ChildArguments(manifest)) command += " " + ShellQuote(a);
  for (const RunSpec& r : runs) {
    const std::string run_dir = RunDir(dir, r.id);
    fs::create_directories(run_dir, ec);
    if (ec) throw std::invalid_argument("cannot create run folder " + run_dir + ": " + ec.message());
    const std::string scenario = DerivedScenarioSource(c, r);
    const std::string path = run_dir + "/scenario.lua";
    std::string old;
    if (fs::exists(path, ec)) old = ReadText(path);
    if (old != scenario) WriteFileAtomic(path, scenario);
    WriteFileAtomic(run_dir + "/command.txt", "cd " + ShellQuote(fs::absolute(run_dir).string()) + " &&\n" + ShellQuote(exe) + command + "\n");
  }
}

CampaignRunState ReadRunState(const std::string& dir, const std::string& id) {
  CampaignRunState s;
  const std::string path = RunDir(CampaignDir(dir), id) + "/run.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) return s;  // not run yet (or interrupted)
  try {
    const Json doc = ReadJsonObject(path);
    const JsonFields j(doc, path);
    s.state = j.String("state");
    if (s.state != "done" && s.state != "error" && s.state != "crashed" && s.state != "timeout" && s.state != "unreadable") {
      j.Fail("state", "done, error, crashed, timeout or unreadable", &j.json().at("state"));
    }
    s.exit_code = static_cast<int>(j.Integer("exit_code", -1, 255));
    s.signal = static_cast<int>(j.Integer("signal", 0, 128));
    s.wall_s = j.Number("wall_s", 0.0);
    s.cpu_s = j.Number("cpu_s", 0.0);
    s.started_unix = j.Number("started_unix", 0.0);
    s.ended_unix = j.Number("ended_unix", 0.0);
    s.result = j.String("result", "");
    s.host = j.String("host", "");
    s.problem = j.String("problem", "");
    if (s.state == "done" && s.result != "pass" && s.result != "fail") j.Fail("result", "\"pass\" or \"fail\" for a done run", &j.json().at("result"));
    if (s.state == "done") {
      // Done only while its summary.json still says so: one lost or cut since is unreadable
      // (and is run again on a resume), never a pass.
      const std::string summary_path = RunDir(CampaignDir(dir), id) + "/summary.json";
      const Json summary = ReadJsonObject(summary_path);
      const JsonFields f(summary, summary_path);
      if (f.String("result") != s.result) {
        f.Fail("result", "\"" + s.result + "\" as run.json records", &summary.at("result"));
      }
    }
  } catch (const std::invalid_argument& e) {
    s = CampaignRunState{};
    s.state = "unreadable";
    s.problem = e.what();
  }
  return s;
}

std::string ResolveRunId(const Json& manifest, const std::string& id_or_index) {
  const Json& runs = manifest.at("runs");
  if (runs.empty()) throw std::invalid_argument("campaign-run: the campaign has no runs");
  for (const Json& r : runs) {
    if (r.at("id").get<std::string>() == id_or_index) return id_or_index;
  }
  char* end = nullptr;
  const long k = std::strtol(id_or_index.c_str(), &end, 10);
  if (!id_or_index.empty() && *end == '\0' && k >= 0 && k < static_cast<long>(runs.size())) {
    return runs[static_cast<std::size_t>(k)].at("id").get<std::string>();
  }
  throw std::invalid_argument("campaign-run: no run " + id_or_index + " (ids " + runs.front().at("id").get<std::string>() +
                              " to " + runs.back().at("id").get<std::string>() + ")");
}

CampaignTally Tally(const std::string& dir) {
  const Json m = ReadManifest(dir);
  CampaignTally t;
  for (const Json& r : m.at("runs")) {
    const CampaignRunState s = ReadRunState(dir, r.at("id").get<std::string>());
    ++t.total;
    if (s.state == "done") {
      ++t.done;
    } else if (s.state == "missing") {
      ++t.missing;
    } else if (s.state == "unreadable") {
      ++t.unreadable;
    } else {
      ++t.failed;
    }
  }
  return t;
}

CampaignTally RunLocal(const std::string& dir_in, const LocalOptions& o, std::ostream& log) {
  const std::string dir = CampaignDir(dir_in);
  const Json manifest = ReadManifest(dir);
  CheckInputsUnchanged(dir, manifest);
  const std::vector<std::string> args = ChildArguments(manifest);
  const std::string exe = SelfExecutable();
  const double timeout_s = CampaignTimeout(manifest, o.timeout_s);
  std::vector<std::string> pending;
  CampaignTally t;
  for (const Json& r : manifest.at("runs")) {
    const std::string id = r.at("id").get<std::string>();
    ++t.total;
    if (NeedsRun(ReadRunState(dir, id))) {
      pending.push_back(id);
    } else {
      ++t.done;
    }
  }
  std::reverse(pending.begin(), pending.end());  // pop_back takes them in order
  const int to_run = static_cast<int>(pending.size());
  const SignalGuard guard;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0 - std::chrono::seconds(10);
  const bool tty = isatty(2) != 0;
  std::vector<Child> running;
  int finished = 0;
  const auto progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!o.progress || (!force && now - last_progress < std::chrono::milliseconds(tty ? 250 : 10000))) return;
    last_progress = now;
    const double el = std::chrono::duration<double>(now - t0).count();
    const double rate = el > 0 ? finished / el : 0.0;
    const double eta = rate > 0 ? (to_run - finished) / rate : NAN;
    std::string line;
    line = fmt::format("campaign {}: {}/{} done, {} failed, {} running, {:.2f} runs/s, elapsed {}, ETA {}",
                  manifest.value("name", "").c_str(), t.done, t.total, t.failed, running.size(), rate,
                  FormatDuration(el).c_str(), FormatDuration(eta).c_str());
    log << (tty ? "\r" : "") << line << (tty ? "\x1b[K" : "\n") << std::flush;
  };
  while (!pending.empty() || !running.empty()) {
    while (SignalGuard::received() == 0 && static_cast<int>(running.size()) < std::max(1, o.jobs) && !pending.empty()) {
      running.push_back(Spawn(exe, args, RunDir(dir, pending.back()), pending.back()));
      pending.pop_back();
    }
    if (SignalGuard::received() != 0) {
      for (Child& c : running) kill(c.pid, SIGTERM);  // they write their run folders and exit
      pending.clear();
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      struct rusage usage {};
      const pid_t r = wait4(it->pid, &status, WNOHANG, &usage);
      if (r == it->pid) {
        reaped = true;
        if (SignalGuard::received() == 0) {  // an interrupted run stays missing: resumed later
          const CampaignRunState s = Finish(dir, *it, status, usage);
          ++finished;
          ++t.ran;
          (s.state == "done" ? t.done : s.state == "unreadable" ? t.unreadable : t.failed) += 1;
          if (s.state != "done") {
            log << (tty ? "\r\x1b[K" : "") << "campaign: run " << it->id << " " << s.state
                << (s.exit_code >= 0 ? " (exit " + std::to_string(s.exit_code) + ")" : s.signal ? " (signal " + std::to_string(s.signal) + ")" : "")
                << (s.problem.empty() ? "" : ": " + s.problem) << ": see " << RunDir(dir, it->id) << "/log.txt\n";
          }
        }
        it = running.erase(it);
        continue;
      }
      const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      if (timeout_s > 0 && age > timeout_s && !it->killed_for_timeout) {
        it->killed_for_timeout = true;
        kill(it->pid, SIGKILL);
      }
      ++it;
    }
    progress(false);
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  progress(true);
  if (tty && o.progress) log << "\n";
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.missing = t.total - t.done - t.failed - t.unreadable;
  if (SignalGuard::received() != 0) {
    throw Interrupted(SignalGuard::received(), std::string("campaign interrupted by ") + SignalGuard::Name(SignalGuard::received()) +
                                                   "; run it again to resume");
  }
  return t;
}

CampaignRunState ExecuteRun(const std::string& dir_in, const std::string& id, double timeout_s) {
  const std::string dir = CampaignDir(dir_in);
  const Json manifest = ReadManifest(dir);
  CheckInputsUnchanged(dir, manifest);
  timeout_s = CampaignTimeout(manifest, timeout_s);
  Child c = Spawn(SelfExecutable(), ChildArguments(manifest), RunDir(dir, id), id);
  while (true) {
    int status = 0;
    struct rusage usage {};
    const pid_t r = wait4(c.pid, &status, WNOHANG, &usage);
    if (r == c.pid) return Finish(dir, c, status, usage);
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    if (timeout_s > 0 && age > timeout_s && !c.killed_for_timeout) {
      c.killed_for_timeout = true;
      kill(c.pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace tiltops::campaign
