// tiltops: the one executable. A thin main over the libraries (cli/cli.cpp).
#include "cli/cli.hpp"
#include "persistence/journal.hpp"
#include "util/main_heap.hpp"

int main(int argc, char** argv) {
  // Before any thread: the session's heap on huge pages (util/main_heap.hpp says why).
  tiltops::util::PrepareMainHeap();
  tiltops::persistence::ConfigureSqlite();  // before SQLite's first use
  return tiltops::cli::RunCli(argc, argv);
}
