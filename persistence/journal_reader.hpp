// Reading a session.db that this process did not write (issue 26): `tiltops journal`, its
// `--sql` queries, and a rewind's `--from` parent all open the file through JournalReader,
// the one read-only way in:
//   * SQLITE_OPEN_READONLY | SQLITE_OPEN_NOFOLLOW (a symbolic link as session.db is refused);
//   * an authorizer that allows reads only: SELECT, reading columns, recursive CTEs, a
//     whitelist of pure functions and of PRAGMAs that only read. Refused, at prepare time,
//     with the action named: ATTACH and DETACH (and so `VACUUM INTO`, which attaches its
//     target), every write (INSERT, UPDATE, DELETE, CREATE, DROP, ALTER), transactions,
//     pragmas that set anything (writable_schema, user_version = ...), load_extension and
//     every function off the list; a statement SQLite does not call read-only
//     (sqlite3_stmt_readonly: VACUUM) is refused too;
//   * defensive mode and an untrusted schema (no function from a view or trigger of a
//     foreign file runs outside the authorizer), no attached databases, values up to 16 MiB;
//   * a wall-clock budget enforced by a progress handler (a recursive CTE that never ends
//     is interrupted, the limit named);
//   * SQLite's own text for a file that is not a database, malformed or truncated, and
//     "empty" / "no tiltops journal" where SQLite would only see a database of version 0.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace tiltops::persistence {

struct JournalQueryLimits {
  double max_seconds = 30.0;        // wall time of the whole query (all its statements)
  std::size_t max_rows = 1000000;   // rows printed, all statements together
  std::size_t max_bytes = 64u << 20;  // bytes printed
};

class JournalReader {
 public:
  struct StmtFinalize {
    void operator()(sqlite3_stmt* s) const;
  };
  using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

  // Opens `path` read-only. Every message is "PREFIX: why" (prefix: e.g. "journal runs/a/session.db").
  // Throws std::invalid_argument when the file is not a regular file or SQLite cannot open it.
  JournalReader(const std::string& path, std::string prefix, double max_seconds = 30.0);
  ~JournalReader();
  JournalReader(const JournalReader&) = delete;
  JournalReader& operator=(const JournalReader&) = delete;

  sqlite3* db() const { return db_; }
  const std::string& path() const { return path_; }

  // The journal's schema version (PRAGMA user_version) after checking that the file is a
  // whole database: empty, not a database, malformed, truncated (its header counts more
  // pages than the file holds) or a database without a `run` table are refused by name.
  int SchemaVersion();

  // Prepares the first statement of `sql` under the authorizer; `tail` (if given) gets the
  // rest. Returns a null Stmt for a text without a statement (blanks, comments).
  Stmt Prepare(std::string_view sql, std::string_view* tail = nullptr);
  // true on a row, false when done; anything else throws SQLite's text (corrupt, interrupted).
  bool Step(sqlite3_stmt* s);

  [[noreturn]] void Fail(const std::string& why) const;

  // Internal: the authorizer's verdict, for the message of a refused statement.
  std::string refused_;
  double budget_s_ = 30.0;
  double deadline_ = 0.0;  // steady-clock seconds

 private:
  std::string path_, prefix_;
  sqlite3* db_ = nullptr;
};

// The result of `sql` (one or more statements separated by ';') over the journal at
// `db_path`, tab-separated with a header line per statement (a blank line between
// statements). Every statement is prepared before any runs: one refused statement and
// none runs. The output is held until the query ends and written only when within the
// limits. Throws std::invalid_argument naming the file, the statement and the reason.
void QueryJournal(const std::string& db_path, const std::string& sql, std::ostream& out,
                  const JournalQueryLimits& limits = {});

// The operator's log of the journal at `db_path` (time, who, kind, what) and the commands' count.
void PrintJournal(const std::string& db_path, std::ostream& out);

}  // namespace tiltops::persistence
