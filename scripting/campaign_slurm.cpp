// sbatch and squeue, run as child processes without a shell (see campaign_slurm.hpp).
#include "scripting/campaign_slurm.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

#include "scripting/campaign_runner.hpp"
#include "util/input_file.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr int kMaxArrayIndex = 1000;  // Slurm's default MaxArraySize is 1001

struct Captured {
  int status = -1;  // exit code, or -1 when it could not run or was killed
  std::string output;  // stdout and stderr
};

// Runs argv[0] found on PATH, capturing its output.
Captured RunCapture(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    if (dup2(fds[1], 1) < 0 || dup2(fds[1], 2) < 0) _exit(126);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  Captured c;
  char buf[4096];
  ssize_t n = 0;
  while ((n = read(fds[0], buf, sizeof buf)) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    c.output.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (c.status == 127) c.output = args[0] + ": command not found (is Slurm installed and on PATH?)";
  return c;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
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

std::vector<std::string> SubmitSlurm(const std::string& dir_in, const SlurmOptions& o, double timeout_s,
                                     std::ostream& log) {
  const std::string dir = fs::absolute(dir_in).lexically_normal().string();
  const Json manifest = ReadManifest(dir);
  std::vector<int> pending;
  for (const Json& r : manifest.at("runs")) {
    if (NeedsRun(ReadRunState(dir, r.at("id").get<std::string>()))) pending.push_back(r.at("index").get<int>());
  }
  if (pending.empty()) return {};
  std::error_code ec;
  fs::create_directories(dir + "/slurm", ec);
  if (ec) throw std::runtime_error("cannot create " + dir + "/slurm: " + ec.message());
  const std::string script = dir + "/slurm/job.sh";
  std::string text = "#!/bin/bash\n# tiltops campaign " + manifest.value("name", "") +
                     ": one run per array element; $1 is the index offset of this array.\n"
                     "#SBATCH --job-name=tiltops-" + manifest.value("name", "campaign") + "\n"
                     "#SBATCH --output=" + dir + "/slurm/%A_%a.out\n"
                     "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!o.partition.empty()) text += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) text += "#SBATCH --time=" + o.time + "\n";
  if (!o.mem.empty()) text += "#SBATCH --mem=" + o.mem + "\n";
  for (const std::string& e : o.extra) text += "#SBATCH " + e + "\n";
  text += "exec " + ShellQuote(SelfExecutable()) + " campaign-run " + ShellQuote(dir) + " $(( SLURM_ARRAY_TASK_ID + ${1:-0} ))" +
          (timeout_s > 0 ? " --timeout " + std::to_string(timeout_s) : std::string()) + "\n";
  WriteText(script, text, true);

  std::vector<std::string> jobs;
  for (std::size_t i = 0; i < pending.size();) {
    const int offset = pending[i] / (kMaxArrayIndex + 1) * (kMaxArrayIndex + 1);
    std::vector<int> chunk;
    for (; i < pending.size() && pending[i] - offset <= kMaxArrayIndex; ++i) chunk.push_back(pending[i] - offset);
    const Captured c = RunCapture({"sbatch", "--parsable", "--array=" + ArraySpec(chunk), script, std::to_string(offset)});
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

}  // namespace tiltops::scripting
