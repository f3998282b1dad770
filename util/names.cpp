#include "util/names.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "util/echo_value.hpp"

namespace tiltops::util {
namespace fs = std::filesystem;
namespace {

// The first problem with `name` as one path component, or empty when it is plain.
std::string NameProblem(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > kMaxNameBytes) return fmt::format("must be at most {} bytes, got {}", kMaxNameBytes, name.size());
  if (name == "." || name == "..") return "must not be '.' or '..'";
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c == 0) return fmt::format("must not hold a NUL byte (at byte {})", i);
    if (c == '/') return "must be a plain name (no '/')";
    if (c < 0x20 || c == 0x7f) return fmt::format("must not hold a control character (byte {} is 0x{:02x})", i, c);
  }
  return {};
}

// Two paths name the same file (or would, once created): compared as absolute normal paths
// with symbolic links of existing parts resolved.
fs::path Canonical(const std::string& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) c = fs::absolute(p, ec).lexically_normal();
  return c;
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return a == b;
}

// `inner` is `outer` or lies inside it.
bool Within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

bool IsPlainName(std::string_view name) { return NameProblem(name).empty(); }

void CheckPlainName(std::string_view name, std::string_view what) {
  const std::string problem = NameProblem(name);
  if (!problem.empty()) throw std::invalid_argument(fmt::format("{} {}: got {}", what, problem, EchoValue(name)));
}

void CheckPathText(std::string_view path, std::string_view what) {
  if (path.empty()) throw std::invalid_argument(fmt::format("{}: the path is empty", what));
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto c = static_cast<unsigned char>(path[i]);
    if (c == 0) {
      throw std::invalid_argument(fmt::format("{}: the path holds a NUL byte at byte {} (a C API would stop there): {}",
                                              what, i, EchoValue(path)));
    }
    if (c < 0x20 || c == 0x7f) {
      throw std::invalid_argument(
          fmt::format("{}: the path holds a control character at byte {}: {}", what, i, EchoValue(path)));
    }
  }
}

void CheckOutputFolder(const std::string& out, std::string_view option, const std::vector<NamedInput>& inputs,
                       const std::vector<std::string>& written, const std::string& parent_run) {
  CheckPathText(out, option);
  const fs::path o = Canonical(out);
  if (!parent_run.empty()) {
    const fs::path p = Canonical(parent_run);
    if (SameFile(o, p) || Within(o, p)) {
      throw std::invalid_argument(fmt::format(
          "{} {}: the output folder is {} {} (its journal and files would be rewritten); "
          "give a folder outside it",
          option, EchoValue(out), SameFile(o, p) ? "the parent run" : "inside the parent run", EchoPath(parent_run)));
    }
  }
  for (const NamedInput& in : inputs) {
    if (in.path.empty()) continue;
    const fs::path i = Canonical(in.path);
    if (SameFile(o, i)) {
      throw std::invalid_argument(
          fmt::format("{} {}: the output folder is the {} file", option, EchoValue(out), in.what));
    }
    for (const std::string& name : written) {
      if (SameFile(o / name, i)) {
        throw std::invalid_argument(fmt::format("{} {}: the command writes {} there, which is its {} {} (an input "
                                                "would be overwritten); give another folder",
                                                option, EchoValue(out), name, in.what, EchoPath(in.path)));
      }
    }
  }
}

void CheckOutputFile(const std::string& out, std::string_view option, const std::vector<NamedInput>& inputs) {
  CheckPathText(out, option);
  const fs::path o = Canonical(out);
  for (const NamedInput& in : inputs) {
    if (in.path.empty()) continue;
    if (SameFile(o, Canonical(in.path))) {
      throw std::invalid_argument(fmt::format("{} {}: the output file is the command's {} (an input would be "
                                              "overwritten); give another file",
                                              option, EchoValue(out), in.what));
    }
  }
}

}  // namespace tiltops::util
