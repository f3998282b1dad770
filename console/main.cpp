// tiltops: the one executable. A thin main over the libraries (console/cli.cpp).
#include "console/cli.hpp"
#include "control/journal.hpp"
#include "util/main_heap.hpp"

int main(int argc, char** argv) {
  // Before any thread: the session's heap on huge pages (util/main_heap.hpp says why).
  tiltops::util::PrepareMainHeap();
  tiltops::control::ConfigureSqlite();  // before SQLite's first use
  return tiltops::console::RunCli(argc, argv);
}
