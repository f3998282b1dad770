// The journal reader (control/journal_reader): a session.db written from the input, read
// back the read-only way: the operator's log, a query over the tables it names, and a
// rewind's parent run (scripting/branch_point).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "persistence/journal_reader.hpp"
#include "fuzz_input.hpp"
#include "scripting/branch_point.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A run folder of this process's own: the input is its session.db.
  static const std::string dir = [] {
    std::string d = "/tmp/tiltops-fuzz-journal-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  static const std::string path = dir + "/session.db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  std::ostringstream out;
  tiltops::persistence::JournalQueryLimits limits;
  limits.max_seconds = 2.0;
  tiltops::fuzz::Refusable([&] { tiltops::persistence::PrintJournal(path, out); });
  tiltops::fuzz::Refusable([&] {
    tiltops::persistence::QueryJournal(path,
                                   "SELECT * FROM run; SELECT * FROM inputs; SELECT * FROM commands; "
                                   "SELECT * FROM telemetry LIMIT 50",
                                   out, limits);
  });
  // A rewind's --from parent: the same file through the branch point's reader.
  tiltops::fuzz::Refusable([&] { (void)tiltops::scripting::ReadParentRun(dir, "rewind"); });
  return 0;
}
