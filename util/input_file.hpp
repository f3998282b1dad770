// The one reader of every file the program reads (issue 26), and the checks for the files
// SQLite opens and the folders a command reads.
//
// A path names a regular file or it is refused before a byte is read: the file is opened
// with O_NONBLOCK (a FIFO nobody writes does not hang the open), then fstat says what it
// really is (FIFO, directory, character or block device, socket). Its size is checked
// against the kind's cap before reading and the cap is enforced while reading (a file that
// grows, or a /proc-like file whose st_size lies, stops at cap + 1 bytes). Text inputs
// refuse a NUL byte (it would cut the text in every C API after us). Every refusal is a
// std::invalid_argument that names the file (echoed through EchoValue), what it was meant
// to be ("scenario", "OPM", ...) and what it is.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace tiltops::util {

// What a file is meant to be and how large it may be: the one table of input caps.
struct InputKind {
  std::string_view what;    // "scenario", "OPM", ... (in every message)
  std::uint64_t max_bytes;  // larger files are refused, naming both sizes
  bool text = true;         // a NUL byte is refused
};

namespace input {
inline constexpr std::uint64_t kMiB = 1024ull * 1024ull;
inline constexpr InputKind kScenario{"scenario", 4 * kMiB};
inline constexpr InputKind kProcedure{"procedure", 4 * kMiB};
inline constexpr InputKind kProcedureLibrary{"procedure library", 4 * kMiB};
inline constexpr InputKind kOpm{"OPM file", 1 * kMiB};
inline constexpr InputKind kOem{"OEM file", 16 * kMiB};  // one satellite's ephemeris
// Operator lines refuse a NUL themselves, naming the line and column (operator_language.cpp).
inline constexpr InputKind kOperatorFile{"operator file", 64 * kMiB, false};
inline constexpr InputKind kCampaign{"campaign file", 4 * kMiB};
inline constexpr InputKind kRunRecord{"run record", 16 * kMiB};  // summary.json, run.json, campaign.json, jobs.json
inline constexpr InputKind kResultCsv{"result table (CSV)", 256 * kMiB};  // campaign results, events.csv
// A run's telemetry.csv is streamed line by line (plots, campaign bands), never held whole:
// its cap only keeps a runaway file out (a year at every frame is about 10 GB).
inline constexpr InputKind kTelemetry{"telemetry (CSV)", 64 * 1024 * kMiB};
}  // namespace input

// The whole file as bytes. Throws std::invalid_argument "PATH: cannot read the WHAT: ...".
std::string ReadInputFile(const std::string& path, const InputKind& kind);
std::string ReadInputFile(const std::string& path, std::string_view what, std::uint64_t max_bytes, bool text = true);

// `path` is a regular file that can be opened for reading (without blocking), for readers
// that open it themselves (SQLite) or stream it (a telemetry.csv read line by line): the same
// refusals as ReadInputFile, the size cap checked once. Returns the size in bytes.
std::uint64_t CheckInputFile(const std::string& path, std::string_view what,
                             std::uint64_t max_bytes = UINT64_MAX);

// `path` is a directory (a run folder, a campaign folder): refusals name what it is instead.
void CheckInputDirectory(const std::string& path, std::string_view what);

// What a path is, as a refusal says it: "a FIFO (named pipe)", "a directory", ... ; "missing"
// when nothing is there. Follows symbolic links.
std::string DescribeFileType(const std::string& path);

}  // namespace tiltops::util
