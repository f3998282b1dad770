// `tiltops journal DIR [--sql "SELECT ..."]`: a run's session journal (session.db) read
// back as an operator's log (time, who, what), or a query over it (docs/design.md,
// "Operations concepts"; the schema is in docs/operators.md).
#pragma once

namespace tiltops::cli {

int RunJournalCommand(int argc, char** argv);

// (The reading itself, read-only: persistence/journal_reader.hpp.)

}  // namespace tiltops::cli
