#include "cli/journal_command.hpp"

#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "persistence/journal.hpp"
#include "persistence/journal_reader.hpp"
#include "util/input_file.hpp"

namespace tiltops::cli {
namespace {

std::string DbPath(const std::string& dir_or_file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(dir_or_file, ec)) return (fs::path(dir_or_file) / "session.db").string();
  return dir_or_file;
}

}  // namespace

int RunJournalCommand(int argc, char** argv) {
  CLI::App app{"The session journal of a run folder (session.db): an operator's log, or a query"};
  app.name("tiltops journal");
  std::string dir, sql;
  app.add_option("DIR", dir, "run folder (or its session.db)")->required();
  app.add_option("--sql", sql,
                 "an SQL query over the journal (read-only: SELECT and PRAGMAs that read; several "
                 "statements run all or none), printed tab-separated");
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const std::string path = DbPath(dir);
    if (sql.empty()) persistence::PrintJournal(path, std::cout);
    else persistence::QueryJournal(path, sql, std::cout);
  } catch (const std::invalid_argument& e) {
    std::cerr << "tiltops " << e.what() << '\n';
    return 2;
  }
  return 0;
}

}  // namespace tiltops::cli
