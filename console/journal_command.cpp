#include "console/journal_command.hpp"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "control/journal.hpp"
#include "util/input_file.hpp"

namespace tiltops::console {
namespace {

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

std::string DbPath(const std::string& dir_or_file) {
  namespace fs = std::filesystem;
  if (fs::is_directory(dir_or_file)) return (fs::path(dir_or_file) / "session.db").string();
  return dir_or_file;
}

Db OpenReadOnly(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw std::invalid_argument(fmt::format("journal: {}: no such file (a run folder holds session.db)", path));
  util::CheckInputFile(path, "session journal");  // issue 26: a FIFO, a device, a NUL in the path
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK)
    throw std::invalid_argument(fmt::format("journal: {}: cannot open: {}", path, raw ? sqlite3_errmsg(raw) : "out of memory"));
  sqlite3_busy_timeout(raw, 2000);
  return db;
}

Stmt Prepare(sqlite3* db, const std::string& path, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
    throw std::invalid_argument(fmt::format("journal: {}: {}", path, sqlite3_errmsg(db)));
  if (!s) throw std::invalid_argument(fmt::format("journal: {}: empty query", path));
  return Stmt(s);
}

std::string Text(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

// The console's time format: hh:mm:ss within the first day, then NdHH:MM:SS.
std::string FormatSimTime(double t) {
  const long total = static_cast<long>(std::floor(t + 1e-6));
  const long d = total / 86400, h = (total % 86400) / 3600, m = (total % 3600) / 60, s = total % 60;
  if (d > 0) return fmt::format("{}d{:02}:{:02}:{:02}", d, h, m, s);
  return fmt::format("{:02}:{:02}:{:02}", h, m, s);
}

}  // namespace

void QueryJournal(const std::string& db_path, const std::string& sql, std::ostream& out) {
  Db db = OpenReadOnly(db_path);
  Stmt s = Prepare(db.get(), db_path, sql);
  const int n = sqlite3_column_count(s.get());
  for (int i = 0; i < n; ++i) out << (i ? "\t" : "") << sqlite3_column_name(s.get(), i);
  if (n > 0) out << '\n';
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    for (int i = 0; i < n; ++i) out << (i ? "\t" : "") << Text(s.get(), i);
    out << '\n';
  }
  if (rc != SQLITE_DONE)
    throw std::invalid_argument(fmt::format("journal: {}: {}", db_path, sqlite3_errmsg(db.get())));
}

void PrintJournal(const std::string& db_path, std::ostream& out) {
  Db db = OpenReadOnly(db_path);
  int version = 0;
  {
    Stmt v = Prepare(db.get(), db_path, "PRAGMA user_version");
    if (sqlite3_step(v.get()) == SQLITE_ROW) version = sqlite3_column_int(v.get(), 0);
  }
  if (version != control::kJournalSchemaVersion)
    throw std::invalid_argument(fmt::format("journal: {}: schema version {}, this tiltops reads {}",
                                            db_path, version, control::kJournalSchemaVersion));
  std::string scenario, hash, seed, procedure, mode, parent, branch;
  {
    Stmt r = Prepare(db.get(), db_path, "SELECT key, value FROM run");
    while (sqlite3_step(r.get()) == SQLITE_ROW) {
      const std::string k = Text(r.get(), 0), v = Text(r.get(), 1);
      if (k == "scenario") scenario = v;
      else if (k == "scenario_hash") hash = v;
      else if (k == "seed") seed = v;
      else if (k == "procedure") procedure = v;
      else if (k == "mode") mode = v;
      else if (k == "parent") parent = v;
      else if (k == "branch_t_s") branch = v;
    }
  }
  out << fmt::format("session {} ({} run, scenario {} #{}, seed {}, {})\n", db_path, mode, scenario,
                     hash.substr(0, 8), seed, procedure.empty() ? "ground loop alone" : procedure);
  double branch_t = -1.0;
  if (!parent.empty()) {
    branch_t = std::stod(branch);
    out << fmt::format("branch of {} at {}: events before it are the parent's, replayed\n", parent,
                       FormatSimTime(branch_t));
  }
  out << fmt::format("{:<11} {:<14} {:<9} {}\n", "time", "who", "kind", "what");
  Stmt e = Prepare(db.get(), db_path, "SELECT t_s, source, kind, text FROM events ORDER BY seq");
  bool marked = branch_t < 0.0;
  while (sqlite3_step(e.get()) == SQLITE_ROW) {
    const double t = sqlite3_column_double(e.get(), 0);
    if (!marked && t >= branch_t) {
      out << fmt::format("── {} ── branch: from here on this run's own history\n", FormatSimTime(branch_t));
      marked = true;
    }
    out << fmt::format("{:<11} {:<14} {:<9} {}\n", FormatSimTime(t), Text(e.get(), 1),
                       Text(e.get(), 2), Text(e.get(), 3));
  }
  Stmt c = Prepare(db.get(), db_path,
                   "SELECT count(*), sum(state = 'executed'), sum(state = 'rejected'), "
                   "sum(state = 'cancelled') FROM commands");
  if (sqlite3_step(c.get()) == SQLITE_ROW)
    out << fmt::format("commands: {} ({} executed, {} rejected, {} cancelled)\n", sqlite3_column_int(c.get(), 0),
                       sqlite3_column_int(c.get(), 1), sqlite3_column_int(c.get(), 2), sqlite3_column_int(c.get(), 3));
}

int RunJournalCommand(int argc, char** argv) {
  CLI::App app{"The session journal of a run folder (session.db): an operator's log, or a query"};
  app.name("tiltops journal");
  std::string dir, sql;
  app.add_option("DIR", dir, "run folder (or its session.db)")->required();
  app.add_option("--sql", sql, "an SQL query over the journal (read-only), printed tab-separated");
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const std::string path = DbPath(dir);
    if (sql.empty()) PrintJournal(path, std::cout);
    else QueryJournal(path, sql, std::cout);
  } catch (const std::invalid_argument& e) {
    std::cerr << "tiltops " << e.what() << '\n';
    return 2;
  }
  return 0;
}

}  // namespace tiltops::console
