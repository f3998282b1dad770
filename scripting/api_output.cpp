// The procedure API: files in the run folder (output.write, output.append).
#include "scripting/api_support.hpp"
#include "scripting/headless_run.hpp"
#include "util/echo_value.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tiltops::scripting {

namespace {

// output.write(name, text) / output.append(name, text): a file in the run folder only.
int OutputWrite(lua_State* L, bool append) {
  const char* what = append ? "output.append" : "output.write";
  const char* name = luaL_checkstring(L, 1);
  size_t len = 0;
  const char* text = luaL_checklstring(L, 2, &len);
  EngineState* e = EngineOf(L);
  ErrorText err;
  {
    try {
      const std::string n = name;
      const bool plain = !n.empty() && n.size() <= 128 && n[0] != '.' &&
                         std::all_of(n.begin(), n.end(), [](char c) {
                           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                         });
      if (!plain) {
        throw std::invalid_argument(util::EchoValue(n) + " is outside the run folder: give a plain file name (letters, digits, _ - .), no path");
      }
      for (const std::string& r : RunFolderFiles()) {  // issue 26: the journal's files too
        if (n == r) throw std::invalid_argument(util::EchoValue(n) + " is written by the session itself");
      }
      if (e->options.out_dir.empty()) throw std::invalid_argument("this run has no run folder to write to");
      // The run folder's share of one procedure is capped: what it has written (a rewrite
      // replaces a file's share) plus this.
      auto it = std::find_if(e->output_files.begin(), e->output_files.end(), [&](const auto& f) { return f.first == n; });
      const std::size_t before = it == e->output_files.end() ? 0 : it->second;
      const std::size_t after = append ? before + len : len;
      const std::size_t total = e->output_bytes - before + after;
      if (total > e->options.output_limit_bytes) {
        throw std::invalid_argument(util::EchoValue(n) + ": the procedure's files in the run folder would reach " +
                                    std::to_string(total) + " bytes, over its limit of " +
                                    std::to_string(e->options.output_limit_bytes) + " bytes");
      }
      if (it == e->output_files.end()) e->CountCreated(Created::kOutputFile);
      const std::filesystem::path p = std::filesystem::path(e->options.out_dir) / n;
      std::ofstream f(p, append ? std::ios::app : std::ios::trunc);
      f.write(text, static_cast<std::streamsize>(len));
      f.close();
      if (!f) throw std::invalid_argument("cannot write " + p.string());
      if (it == e->output_files.end()) {
        e->output_files.emplace_back(n, after);
      } else {
        it->second = after;
      }
      e->output_bytes = total;
    } catch (const std::exception& ex) {
      err.From(ex);
    }
  }
  if (err.set) return luaL_error(L, "%s: %s", what, err.text);
  return 0;
}

int L_output_write(lua_State* L) { return OutputWrite(L, false); }
int L_output_append(lua_State* L) { return OutputWrite(L, true); }

const ApiFunction kOutput[] = {
    {"write", L_output_write, "(name, text)",
     "Writes the file `name` in the run folder (a plain name, no path; never the session's own files); at most "
     "64 MiB per procedure."},
    {"append", L_output_append, "(name, text)", "As `output.write`, appending."},
};

}  // namespace

const ApiLibrary& OutputLibrary() {
  static const ApiLibrary lib{"output", kOutput, "Files in the run folder", ""};
  return lib;
}

}  // namespace tiltops::scripting
