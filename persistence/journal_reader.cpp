// The read-only way into a session.db; see persistence/journal_reader.hpp.
#include "persistence/journal_reader.hpp"

#include <sqlite3.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "persistence/journal.hpp"
#include "util/input_file.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down
namespace {

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool OneOf(const char* name, std::initializer_list<std::string_view> names) {
  if (name == nullptr) return false;
  const std::string_view n(name);
  for (std::string_view k : names) {
    if (n == k) return true;
  }
  return false;
}

// Functions without side effects whose result is bounded by SQLITE_LIMIT_LENGTH (no
// zeroblob, randomblob, load_extension, readfile/writefile, fts3_tokenizer, ...).
bool PureFunction(const char* name) {
  return OneOf(name, {"count", "sum", "total", "avg", "min", "max", "group_concat", "string_agg", "abs", "round",
                      "length", "octet_length", "lower", "upper", "substr", "substring", "trim", "ltrim", "rtrim",
                      "replace", "instr", "coalesce", "ifnull", "nullif", "iif", "typeof", "printf", "format",
                      "date", "time", "datetime", "julianday", "strftime", "unixepoch", "like", "glob", "hex",
                      "unhex", "quote", "char", "unicode", "sign", "ceil", "ceiling", "floor", "sqrt", "pow",
                      "power", "exp", "ln", "log", "log10", "log2", "sin", "cos", "tan", "asin", "acos", "atan",
                      "atan2", "sinh", "cosh", "tanh", "pi", "mod", "trunc", "degrees", "radians", "random",
                      "row_number", "rank", "dense_rank", "percent_rank", "cume_dist", "ntile", "lag", "lead",
                      "first_value", "last_value", "nth_value", "json", "json_extract", "json_array_length",
                      "json_type", "json_valid", "json_quote", "json_array", "json_object", "json_group_array",
                      "json_group_object", "json_each", "json_tree", "likely", "unlikely", "likelihood",
                      "changes", "total_changes", "last_insert_rowid", "sqlite_version", "->", "->>"});
}

// PRAGMAs that only read: without an argument, or with the name of a table or index.
bool ReadingPragma(const char* name, const char* arg) {
  if (OneOf(name, {"table_info", "table_xinfo", "table_list", "index_list", "index_info", "index_xinfo",
                   "foreign_key_list", "quick_check", "integrity_check"})) {
    return true;
  }
  return arg == nullptr &&
         OneOf(name, {"user_version", "schema_version", "application_id", "page_count", "page_size",
                      "freelist_count", "encoding", "data_version", "journal_mode", "database_list",
                      "compile_options", "function_list", "pragma_list", "collation_list", "module_list"});
}

const char* ActionName(int action, const char* table) {
  const bool schema = OneOf(table, {"sqlite_master", "sqlite_schema", "sqlite_temp_master", "sqlite_temp_schema"});
  if (schema && (action == SQLITE_INSERT || action == SQLITE_DELETE)) return "a change of the schema (CREATE, DROP)";
  switch (action) {
    case SQLITE_ATTACH: return "ATTACH (and VACUUM INTO, which attaches its target)";
    case SQLITE_DETACH: return "DETACH";
    case SQLITE_INSERT: return "INSERT";
    case SQLITE_UPDATE: return "UPDATE";
    case SQLITE_DELETE: return "DELETE";
    case SQLITE_TRANSACTION: return "a transaction (BEGIN, COMMIT, ROLLBACK)";
    case SQLITE_SAVEPOINT: return "SAVEPOINT";
    case SQLITE_ALTER_TABLE: return "ALTER TABLE";
    case SQLITE_ANALYZE: return "ANALYZE";
    case SQLITE_REINDEX: return "REINDEX";
    case SQLITE_CREATE_VTABLE: return "CREATE VIRTUAL TABLE";
    case SQLITE_DROP_VTABLE: return "DROP VIRTUAL TABLE";
    default: break;
  }
  if (action >= SQLITE_CREATE_INDEX && action <= SQLITE_DROP_VIEW) return "a change of the schema (CREATE, DROP)";
  return "this statement";
}

// The first refusal of a statement is its message (a DROP TABLE is asked as DROP, then as
// the DELETE from sqlite_master that it would do).
int Deny(JournalReader* reader, std::string why) {
  if (reader->refused_.empty()) reader->refused_ = std::move(why);
  return SQLITE_DENY;
}

int Authorize(void* self, int action, const char* a1, const char* a2, const char* /*db*/, const char* /*trigger*/) {
  auto* reader = static_cast<JournalReader*>(self);
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_UPDATE:
      // A table-valued PRAGMA (pragma_table_info) asks to update sqlite_master's columns when
      // it reads the schema; nothing can write it here (read-only connection, defensive mode,
      // sqlite3_stmt_readonly checked), and a user's UPDATE of it is refused by all three.
      if (OneOf(a1, {"sqlite_master", "sqlite_schema", "sqlite_temp_master"})) return SQLITE_OK;
      return Deny(reader, "UPDATE is refused: the query is read-only (SELECT, and PRAGMAs that read)");
    case SQLITE_FUNCTION:
      if (PureFunction(a2)) return SQLITE_OK;
      return Deny(reader, fmt::format("the function {}() is refused (only pure functions: the query is read-only)",
                                     a2 ? util::QuoteForMessage(a2) : "?"));
    case SQLITE_PRAGMA:
      if (ReadingPragma(a1, a2)) return SQLITE_OK;
      return Deny(reader, fmt::format("PRAGMA {}{} is refused (only PRAGMAs that read: the query is read-only)",
                                      a1 ? a1 : "?", a2 ? " = " + util::QuoteForMessage(a2) : std::string()));
    default:
      return Deny(reader, fmt::format("{} is refused: the query is read-only (SELECT, and PRAGMAs that read)",
                                      ActionName(action, a1)));
  }
}

int Progress(void* self) {
  auto* reader = static_cast<JournalReader*>(self);
  if (NowSeconds() <= reader->deadline_) return 0;
  reader->refused_.clear();
  reader->refused_ = fmt::format("the query ran longer than {:g} s (the limit of a journal query) and was stopped",
                                 reader->budget_s_);
  return 1;
}

std::string Text(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s, i)))
           : std::string();
}

// The console's time format: hh:mm:ss within the first day, then NdHH:MM:SS.
std::string FormatSimTime(double t) {
  if (!std::isfinite(t) || std::fabs(t) > 1e12) return fmt::format("{}", t);
  const long total = static_cast<long>(std::floor(t + 1e-6));
  const long d = total / 86400, h = (total % 86400) / 3600, m = (total % 3600) / 60, s = total % 60;
  if (d > 0) return fmt::format("{}d{:02}:{:02}:{:02}", d, h, m, s);
  return fmt::format("{:02}:{:02}:{:02}", h, m, s);
}

}  // namespace

void JournalReader::StmtFinalize::operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }

JournalReader::JournalReader(const std::string& path, std::string prefix, double max_seconds)
    : budget_s_(max_seconds), path_(path), prefix_(std::move(prefix)) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (ec || !std::filesystem::exists(status)) Fail("no such file (a run folder holds session.db)");
  if (std::filesystem::is_symlink(status)) {
    Fail("is a symbolic link (to " + util::DescribeFileType(path) + "): a journal is read only from a regular file");
  }
  if (!std::filesystem::is_regular_file(status)) Fail("is " + util::DescribeFileType(path) + ", not a regular file");
  const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOFOLLOW, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    Fail("cannot open: " + why);
  }
  sqlite3_busy_timeout(db_, 2000);
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, nullptr);
  sqlite3_limit(db_, SQLITE_LIMIT_ATTACHED, 0);
  sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, 16 << 20);
  sqlite3_limit(db_, SQLITE_LIMIT_SQL_LENGTH, 1 << 20);
  sqlite3_set_authorizer(db_, Authorize, this);
  deadline_ = NowSeconds() + budget_s_;
  sqlite3_progress_handler(db_, 1000, Progress, this);
}

JournalReader::~JournalReader() { sqlite3_close(db_); }

void JournalReader::Fail(const std::string& why) const { throw std::invalid_argument(prefix_ + ": " + why); }

JournalReader::Stmt JournalReader::Prepare(std::string_view sql, std::string_view* tail) {
  sqlite3_stmt* s = nullptr;
  const char* rest = nullptr;
  refused_.clear();
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &s, &rest);
  Stmt stmt(s);
  if (rc != SQLITE_OK) Fail(refused_.empty() ? std::string(sqlite3_errmsg(db_)) : refused_);
  if (tail != nullptr) *tail = sql.substr(static_cast<std::size_t>(rest - sql.data()));
  if (stmt && !sqlite3_stmt_readonly(stmt.get())) {
    Fail("this statement would write (VACUUM, VACUUM INTO, ...) and is refused: the query is read-only");
  }
  return stmt;
}

bool JournalReader::Step(sqlite3_stmt* s) {
  refused_.clear();
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Fail(refused_.empty() ? std::string(sqlite3_errmsg(db_)) : refused_);
}

int JournalReader::SchemaVersion() {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path_, ec);
  if (!ec && size == 0) Fail("is empty (0 bytes): not a tiltops journal");
  const auto one = [&](const char* sql) -> long long {
    Stmt s = Prepare(sql);
    return Step(s.get()) ? sqlite3_column_int64(s.get(), 0) : 0;
  };
  const long long version = one("PRAGMA user_version");
  const long long pages = one("PRAGMA page_count"), page_size = one("PRAGMA page_size");
  // A journal left by a finished or killed run has its pages in the file (or in the -wal
  // beside it while a run is live): a header counting more than the file holds is a cut file.
  const auto wal = std::filesystem::file_size(path_ + "-wal", ec);
  const bool no_wal = ec || wal == 0;
  if (no_wal && !ec && pages > 0 && page_size > 0 &&
      static_cast<unsigned long long>(pages) * static_cast<unsigned long long>(page_size) > size) {
    Fail(fmt::format("is truncated: its header counts {} pages of {} bytes ({} bytes), the file has {} bytes", pages,
                     page_size, pages * page_size, size));
  }
  if (one("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'run'") == 0) {
    Fail(fmt::format("is an SQLite database (version {}) but not a tiltops journal (no table `run`)", version));
  }
  return static_cast<int>(version);
}

void QueryJournal(const std::string& db_path, const std::string& sql, std::ostream& out,
                  const JournalQueryLimits& limits) {
  JournalReader reader(db_path, "journal " + db_path, limits.max_seconds);
  // Every statement prepared (and so authorized) before the first runs.
  std::vector<JournalReader::Stmt> statements;
  std::string_view rest = sql;
  while (!rest.empty()) {
    std::string_view tail;
    JournalReader::Stmt s;
    try {
      s = reader.Prepare(rest, &tail);
    } catch (const std::invalid_argument& e) {
      const std::size_t start = rest.find_first_not_of(" \t\r\n");
      const std::string_view text = start == std::string_view::npos ? rest : rest.substr(start);
      throw std::invalid_argument(fmt::format("{} (--sql statement {}: {}); nothing was run", e.what(),
                                              statements.size() + 1,
                                              util::QuoteForMessage(text.substr(0, text.find(';')))));
    }
    if (s) statements.push_back(std::move(s));
    if (tail.size() >= rest.size()) break;  // nothing more was consumed: the end
    rest = tail;
  }
  if (statements.empty()) reader.Fail("--sql holds no statement");
  std::string text;
  std::size_t rows = 0;
  const auto check = [&] {
    if (rows > limits.max_rows) {
      reader.Fail(fmt::format("the query gives more than {} rows (the limit of a journal query); nothing was printed: "
                              "narrow it with WHERE or LIMIT",
                              limits.max_rows));
    }
    if (text.size() > limits.max_bytes) {
      reader.Fail(fmt::format("the query gives more than {} bytes (the limit of a journal query); nothing was printed: "
                              "narrow it with WHERE or LIMIT",
                              limits.max_bytes));
    }
  };
  for (std::size_t k = 0; k < statements.size(); ++k) {
    sqlite3_stmt* s = statements[k].get();
    if (k > 0) text += '\n';
    const int n = sqlite3_column_count(s);
    for (int i = 0; i < n; ++i) {
      text += i ? "\t" : "";
      const char* name = sqlite3_column_name(s, i);
      text += name ? name : "";
    }
    if (n > 0) text += '\n';
    while (reader.Step(s)) {
      ++rows;
      for (int i = 0; i < n; ++i) {
        text += i ? "\t" : "";
        text += Text(s, i);
      }
      text += '\n';
      check();
    }
    check();
  }
  out << text;
}

void PrintJournal(const std::string& db_path, std::ostream& out) {
  JournalReader reader(db_path, "journal " + db_path);
  const int version = reader.SchemaVersion();
  if (version != kJournalSchemaVersion) {
    reader.Fail(fmt::format("schema version {}, this tiltops reads {}", version, kJournalSchemaVersion));
  }
  std::string scenario, hash, seed, procedure, mode, parent, branch;
  {
    JournalReader::Stmt r = reader.Prepare("SELECT key, value FROM run");
    while (reader.Step(r.get())) {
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
  std::string head = fmt::format("session {} ({} run, scenario {} #{}, seed {}, {})\n", db_path, mode, scenario,
                                 hash.substr(0, 8), seed, procedure.empty() ? "ground loop alone" : procedure);
  double branch_t = -1.0;
  if (!parent.empty()) {
    std::size_t used = 0;
    try {
      branch_t = std::stod(branch, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != branch.size() || !std::isfinite(branch_t)) {
      reader.Fail("run.branch_t_s must be a number of seconds, got " + util::QuoteForMessage(branch));
    }
    head += fmt::format("branch of {} at {}: events before it are the parent's, replayed\n", parent,
                        FormatSimTime(branch_t));
  }
  out << head << fmt::format("{:<11} {:<14} {:<9} {}\n", "time", "who", "kind", "what");
  JournalReader::Stmt e = reader.Prepare("SELECT t_s, source, kind, text FROM events ORDER BY seq");
  bool marked = branch_t < 0.0;
  while (reader.Step(e.get())) {
    const double t = sqlite3_column_double(e.get(), 0);
    if (!marked && t >= branch_t) {
      out << fmt::format("── {} ── branch: from here on this run's own history\n", FormatSimTime(branch_t));
      marked = true;
    }
    out << fmt::format("{:<11} {:<14} {:<9} {}\n", FormatSimTime(t), Text(e.get(), 1), Text(e.get(), 2),
                       Text(e.get(), 3));
  }
  JournalReader::Stmt c = reader.Prepare(
      "SELECT count(*), sum(state = 'executed'), sum(state = 'rejected'), sum(state = 'cancelled') FROM commands");
  if (reader.Step(c.get())) {
    out << fmt::format("commands: {} ({} executed, {} rejected, {} cancelled)\n", sqlite3_column_int64(c.get(), 0),
                       sqlite3_column_int64(c.get(), 1), sqlite3_column_int64(c.get(), 2),
                       sqlite3_column_int64(c.get(), 3));
  }
}

}  // namespace tiltops::persistence
