// sbatch and squeue, run as child processes without a shell (see campaign_slurm.hpp).
#include "campaign/campaign_slurm.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "campaign/campaign_runner.hpp"
#include "util/child_process.hpp"
#include "util/input_file.hpp"

namespace tiltops::campaign {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kMaxArrayIndex = 1000;  // Slurm's default MaxArraySize is 1001

struct Captured {
  int status = -1;  // exit code, or -1 when it could not run or was killed
  std::string output;  // stdout and stderr
};

// Runs args[0] found on PATH without a shell (util/child_process.hpp), capturing its output.
Captured RunCapture(const std::vector<std::string>& args) {
  const util::ChildResult r = util::RunCaptured(args);
  Captured c;
  c.status = r.started ? (r.signal == 0 ? r.exit_code : -1) : 127;
  c.output = r.output;
  if (!r.started) c.output = args[0] + ": command not found (is Slurm installed and on PATH?)";
  return c;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

// At most ~100 characters of a value for a message, control characters as \xNN.
std::string ShownValue(const std::string& s) {
  std::string out;
  for (char ch : s.substr(0, 100)) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(ch)));
    } else {
      out += ch;
    }
  }
  return s.size() > 100 ? out + "... (" + std::to_string(s.size()) + " bytes)" : out;
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

void WriteText(const std::string& path, const std::string& text, bool executable) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  if (executable) chmod(path.c_str(), 0755);
}

}  // namespace

std::string ArraySpec(const std::vector<int>& indices) {
  std::string out;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(indices[i]);
    if (j > i) out += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return out;
}

std::string SlurmJobName(const std::string& campaign_name) {
  std::string out = "tiltops-";
  for (char ch : campaign_name.substr(0, 64)) {
    out += std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '-' || ch == '.' ? ch : '_';
  }
  return campaign_name.empty() ? "tiltops-campaign" : out;
}

std::vector<std::string> SbatchOptions(const std::string& dir, const std::string& campaign_name, const SlurmOptions& o) {
  const auto check = [](const std::string& field, const std::string& value) {
    for (char ch : value) {
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
        throw std::invalid_argument("slurm " + field + " \"" + ShownValue(value) +
                                    "\": holds a control character (newline, tab, NUL); a Slurm value is one line");
      }
    }
    return value;
  };
  check("folder", dir);
  std::vector<std::string> out{"--job-name=" + SlurmJobName(campaign_name), "--output=" + dir + "/slurm/%A_%a.out",
                               "--ntasks=1", "--cpus-per-task=1"};
  if (!o.partition.empty()) out.push_back("--partition=" + check("partition", o.partition));
  if (!o.time.empty()) out.push_back("--time=" + check("time", o.time));
  if (!o.mem.empty()) out.push_back("--mem=" + check("mem", o.mem));
  for (const std::string& e : o.extra) {
    check("option", e);
    // One option per entry: anything else would be taken for the script, or run a command.
    if (e.size() < 2 || e.front() != '-') {
      throw std::invalid_argument("slurm option \"" + ShownValue(e) + "\": must be one sbatch option such as --qos=short");
    }
    if (e.rfind("--wrap", 0) == 0 || e == "-W" || e.rfind("--export-file", 0) == 0) {
      throw std::invalid_argument("slurm option \"" + ShownValue(e) + "\": not allowed (the job's command is tiltops campaign-run)");
    }
    out.push_back(e);
  }
  return out;
}

std::vector<std::string> SubmitSlurm(const std::string& dir_in, const SlurmOptions& o, double timeout_s,
                                     std::ostream& log) {
  const std::string dir = fs::absolute(dir_in).lexically_normal().string();
  const Json manifest = ReadManifest(dir);
  std::vector<int> pending;
  for (const Json& r : manifest.at("runs")) {
    if (NeedsRun(ReadRunState(dir, r.at("id").get<std::string>()))) pending.push_back(r.at("index").get<int>());
  }
  if (pending.empty()) return {};
  // Nothing the user wrote becomes a line of the script: the options are sbatch arguments,
  // checked before anything is written.
  const std::vector<std::string> options = SbatchOptions(dir, manifest.value("name", ""), o);
  std::error_code ec;
  fs::create_directories(dir + "/slurm", ec);
  if (ec) throw std::runtime_error("cannot create " + dir + "/slurm: " + ec.message());
  const std::string script = dir + "/slurm/job.sh";
  const std::string text = "#!/bin/bash\n# tiltops campaign: one run per array element; $1 is the index offset of this array.\n"
                           "# Submitted with the sbatch options in sbatch.json (none are in this script).\n"
                           "exec " + ShellQuote(SelfExecutable()) + " campaign-run " + ShellQuote(dir) +
                           " $(( SLURM_ARRAY_TASK_ID + ${1:-0} ))" +
                           (timeout_s > 0 ? " --timeout " + std::to_string(timeout_s) : std::string()) + "\n";
  WriteText(script, text, true);
  WriteText(dir + "/slurm/sbatch.json", Json{{"options", options}}.dump(2) + "\n", false);

  std::vector<std::string> jobs;
  for (std::size_t i = 0; i < pending.size();) {
    const int offset = pending[i] / (kMaxArrayIndex + 1) * (kMaxArrayIndex + 1);
    std::vector<int> chunk;
    for (; i < pending.size() && pending[i] - offset <= kMaxArrayIndex; ++i) chunk.push_back(pending[i] - offset);
    std::vector<std::string> args{"sbatch", "--parsable", "--array=" + ArraySpec(chunk)};
    args.insert(args.end(), options.begin(), options.end());
    args.push_back(script);  // the first argument that is not an option: every option is checked to be one
    args.push_back(std::to_string(offset));
    const Captured c = RunCapture(args);
    const std::string out = Trim(c.output);
    if (c.status != 0 || out.empty()) throw std::runtime_error("sbatch failed: " + out);
    const std::string id = out.substr(0, out.find(';'));  // "1234" or "1234;cluster"
    jobs.push_back(id);
    log << "campaign: submitted Slurm job array " << id << " (" << chunk.size() << " runs, --array=" << ArraySpec(chunk)
        << (offset > 0 ? ", offset " + std::to_string(offset) : "") << ")\n";
  }
  Json recorded = Json::array();
  for (const std::string& j : RecordedSlurmJobs(dir)) recorded.push_back(j);
  for (const std::string& j : jobs) recorded.push_back(j);
  WriteText(dir + "/slurm/jobs.json", Json{{"jobs", recorded}}.dump(2) + "\n", false);
  return jobs;
}

std::vector<std::string> RecordedSlurmJobs(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir + "/slurm/jobs.json", ec)) return {};
  const Json j = Json::parse(util::ReadInputFile(dir + "/slurm/jobs.json", util::input::kRunRecord), nullptr, false);
  std::vector<std::string> out;
  if (j.is_object() && j.contains("jobs") && j["jobs"].is_array()) {
    for (const Json& x : j["jobs"]) {
      if (x.is_string()) out.push_back(x.get<std::string>());
    }
  }
  return out;
}

std::string SlurmQueue(const std::vector<std::string>& jobs) {
  if (jobs.empty()) return {};
  std::string list;
  for (const std::string& j : jobs) list += (list.empty() ? "" : ",") + j;
  const Captured c = RunCapture({"squeue", "-h", "-j", list, "-t", "PD,R,CF,CG,S", "-o", "%i %T %M %R"});
  if (c.status != 0) {
    // Finished jobs leave the controller's memory after MinJobAge: nothing queued.
    if (c.output.find("Invalid job id") != std::string::npos) return {};
    throw std::runtime_error("squeue failed: " + Trim(c.output));
  }
  return Trim(c.output);
}

void WaitSlurm(const std::string& dir, const std::vector<std::string>& jobs, double poll_s, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = isatty(2) != 0;
  auto last = t0 - std::chrono::hours(1);
  while (true) {
    const std::string queue = SlurmQueue(jobs);
    std::size_t queued = 0;
    for (std::size_t p = 0; !queue.empty() && p != std::string::npos; p = queue.find('\n', p + 1)) ++queued;
    const auto now = std::chrono::steady_clock::now();
    if (queue.empty() || tty || now - last > std::chrono::seconds(30)) {
      last = now;
      const CampaignTally t = Tally(dir);
      std::string line;
      line = fmt::format("campaign (slurm {}): {}/{} done, {} failed, {} tasks queued or running, elapsed {:.0f} s",
                    jobs.empty() ? "" : jobs.front().c_str(), t.done, t.total, t.failed, queued,
                    std::chrono::duration<double>(now - t0).count());
      log << (tty ? "\r" : "") << line << (tty ? "\x1b[K" : "\n") << std::flush;
    }
    if (queue.empty()) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  if (tty) log << "\n";
}

}  // namespace tiltops::campaign
