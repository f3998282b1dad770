// The read-only way into a session.db (persistence/journal_reader.cpp): a query reads and
// never writes, whatever the statement; several statements run all or none; a file that
// is not a whole journal is named as such, with SQLite's own words where it has them.
#include "persistence/journal_reader.hpp"

#include <sqlite3.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "persistence/journal.hpp"
#include "scratch_dir.hpp"

namespace tiltops::persistence {

using namespace control;  // the session whose record these tests read
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-journal-reader") / name;
  fs::create_directories(dir);
  return dir;
}

// A real journal (the writer's schema and run facts), closed.
std::string MakeJournal(const std::string& name) {
  const std::string path = (Scratch(name) / "session.db").string();
  JournalRunInfo info;
  info.scenario_name = "reader-test";
  info.mode = "test";
  info.seed = 7;
  { Journal j(path, info, /*threaded=*/false); }
  return path;
}

std::string Query(const std::string& path, const std::string& sql, const JournalQueryLimits& limits = {}) {
  std::ostringstream out;
  QueryJournal(path, sql, out, limits);
  return out.str();
}

std::string Refusal(const std::string& path, const std::string& sql, const JournalQueryLimits& limits = {}) {
  try {
    Query(path, sql, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

long long RunRows(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT count(*) FROM run", -1, &s, nullptr), SQLITE_OK);
  const long long n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(db);
  return n;
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(JournalReader, AQueryReads) {
  const std::string db = MakeJournal("reads");
  EXPECT_EQ(Query(db, "SELECT value FROM run WHERE key = 'scenario'"), "value\nreader-test\n");
  EXPECT_EQ(Query(db, "PRAGMA user_version"), "user_version\n" + std::to_string(kJournalSchemaVersion) + "\n");
  EXPECT_TRUE(Has(Query(db, "SELECT name FROM pragma_table_info('run')"), "key"));
  EXPECT_EQ(Query(db, "SELECT upper('a'), length('abc'), round(2.5)"), "upper('a')\tlength('abc')\tround(2.5)\nA\t3\t3.0\n");
  EXPECT_EQ(Query(db, "SELECT 1 AS a; SELECT 2 AS b;"), "a\n1\n\nb\n2\n");
  EXPECT_EQ(Query(db, "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c WHERE x < 3) SELECT x FROM c"),
            "x\n1\n2\n3\n");
}

// Every way a statement could write, attach or load is refused at prepare time, the file
// it would have written is not there, and the journal is unchanged.
TEST(JournalReader, EveryWriteIsRefusedAndNothingIsWritten) {
  const std::string db = MakeJournal("writes");
  const fs::path dir = fs::path(db).parent_path();
  const long long rows = RunRows(db);
  const std::string copy = (dir / "copy.db").string(), other = (dir / "other.db").string();
  const struct {
    std::string sql, reason;
  } cases[] = {
      {"VACUUM INTO '" + copy + "'", "would write"},
      {"ATTACH '" + other + "' AS o", "ATTACH"},
      {"ATTACH ':memory:' AS m", "ATTACH"},
      {"DETACH main", "DETACH"},
      {"VACUUM", "would write"},
      {"PRAGMA writable_schema = 1", "PRAGMA writable_schema"},
      {"PRAGMA user_version = 9", "PRAGMA user_version"},
      {"PRAGMA journal_mode = DELETE", "PRAGMA journal_mode"},
      {"INSERT INTO run(key, value) VALUES('x', 'y')", "INSERT"},
      {"UPDATE run SET value = 'z'", "UPDATE"},
      {"DELETE FROM run", "DELETE"},
      {"DROP TABLE run", "change of the schema"},
      {"CREATE TABLE t(x)", "change of the schema"},
      {"CREATE TEMP TABLE t(x)", "change of the schema"},
      {"UPDATE sqlite_master SET sql = ''", "may not be modified"},
      {"ALTER TABLE run RENAME TO r", "ALTER TABLE"},
      {"BEGIN", "transaction"},
      {"SAVEPOINT s", "SAVEPOINT"},
      {"SELECT load_extension('/tmp/x.so')", "load_extension"},
      {"SELECT zeroblob(1000000000)", "zeroblob"},
      {"SELECT randomblob(10)", "randomblob"},
      {"REINDEX", "REINDEX"},
      {"ANALYZE", "ANALYZE"},
  };
  for (const auto& c : cases) {
    const std::string why = Refusal(db, c.sql);
    EXPECT_TRUE(Has(why, "journal " + db) && Has(why, c.reason) && Has(why, "nothing was run")) << c.sql << ": " << why;
  }
  EXPECT_FALSE(fs::exists(copy));
  EXPECT_FALSE(fs::exists(other));
  EXPECT_EQ(RunRows(db), rows);
  EXPECT_EQ(Query(db, "PRAGMA user_version"), "user_version\n" + std::to_string(kJournalSchemaVersion) + "\n");
}

// One refused statement anywhere in the text and none runs (each is prepared first).
TEST(JournalReader, SeveralStatementsRunAllOrNone) {
  const std::string db = MakeJournal("multi");
  const fs::path copy = fs::path(db).parent_path() / "second.db";
  const std::string why = Refusal(db, "SELECT 1; VACUUM INTO '" + copy.string() + "'; SELECT 2");
  EXPECT_TRUE(Has(why, "statement 2") && Has(why, "VACUUM INTO") && Has(why, "nothing was run")) << why;
  EXPECT_FALSE(fs::exists(copy));
  const std::string del = Refusal(db, "SELECT count(*) FROM run; DELETE FROM run");
  EXPECT_TRUE(Has(del, "statement 2") && Has(del, "DELETE")) << del;
  const std::string bad = Refusal(db, "SELECT 1; SELEC nonsense");
  EXPECT_TRUE(Has(bad, "statement 2") && Has(bad, "syntax error")) << bad;
  EXPECT_TRUE(Has(Refusal(db, "  -- only a comment\n"), "no statement"));
}

TEST(JournalReader, AQueryIsBoundedInTimeRowsAndBytes) {
  const std::string db = MakeJournal("bounds");
  JournalQueryLimits quick;
  quick.max_seconds = 0.3;
  const std::string endless =
      Refusal(db, "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT count(*) FROM c", quick);
  EXPECT_TRUE(Has(endless, "longer than 0.3 s") && Has(endless, "limit")) << endless;
  JournalQueryLimits few;
  few.max_rows = 10;
  std::ostringstream out;
  const std::string rows = Refusal(
      db, "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c WHERE x < 11) SELECT x FROM c", few);
  EXPECT_TRUE(Has(rows, "more than 10 rows") && Has(rows, "nothing was printed")) << rows;
  JournalQueryLimits small;
  small.max_bytes = 100;
  const std::string bytes = Refusal(db, "SELECT printf('%200s', 'x')", small);
  EXPECT_TRUE(Has(bytes, "more than 100 bytes")) << bytes;
  // A value over SQLite's length limit (16 MiB) is SQLite's error, not 1 GB of memory.
  const std::string big = Refusal(db, "SELECT replace(printf('%.*c', 20000, 'x'), 'x', printf('%.*c', 20000, 'y'))");
  EXPECT_TRUE(Has(big, "too big")) << big;
}

std::string LogRefusal(const std::string& path) {
  std::ostringstream out;
  try {
    PrintJournal(path, out);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// A session.db that is not a whole journal: named for what it is, never "schema version 0".
TEST(JournalReader, AFileThatIsNotAWholeJournalIsNamed) {
  const fs::path dir = Scratch("broken");
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  const std::string empty = write("empty.db", "");
  EXPECT_TRUE(Has(LogRefusal(empty), "is empty (0 bytes)")) << LogRefusal(empty);
  const std::string garbage = write("garbage.db", std::string(8192, 'x'));
  EXPECT_TRUE(Has(LogRefusal(garbage), "file is not a database")) << LogRefusal(garbage);
  EXPECT_TRUE(Has(Refusal(garbage, "SELECT * FROM run"), "file is not a database"));

  // A real journal cut: in half, to its first page, inside its header.
  const std::string whole = MakeJournal("to-cut");
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 8192u);
  const std::string half = write("half.db", bytes.substr(0, bytes.size() / 2));
  const std::string half_why = LogRefusal(half);
  EXPECT_TRUE(Has(half_why, "truncated") || Has(half_why, "malformed")) << half_why;
  const std::string page = write("page.db", bytes.substr(0, 4096));
  const std::string page_why = LogRefusal(page);
  EXPECT_TRUE(Has(page_why, "truncated") || Has(page_why, "malformed")) << page_why;
  const std::string header = write("header.db", bytes.substr(0, 50));
  const std::string header_why = LogRefusal(header);
  EXPECT_TRUE(Has(header_why, "not a database") || Has(header_why, "malformed")) << header_why;
  // A whole SQLite database that is not a journal.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "other.db").c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  EXPECT_TRUE(Has(LogRefusal((dir / "other.db").string()), "not a tiltops journal"));
  // Not a regular file, or a link.
  EXPECT_TRUE(Has(LogRefusal(dir.string()), "not a regular file")) << LogRefusal(dir.string());
  fs::create_symlink(whole, dir / "link.db");
  EXPECT_TRUE(Has(LogRefusal((dir / "link.db").string()), "symbolic link"));
  EXPECT_TRUE(Has(LogRefusal((dir / "none.db").string()), "no such file"));

  std::ostringstream log;
  PrintJournal(whole, log);
  EXPECT_TRUE(Has(log.str(), "scenario reader-test")) << log.str();
}

}  // namespace
}  // namespace tiltops::persistence
