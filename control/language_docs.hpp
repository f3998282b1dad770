// `tiltops help commands` / `tiltops help instructor` and docs/commands.md: the operator's and
// the instructor's languages, printed from their word tables (OperatorSyntaxTable,
// InstructorSyntaxTable, sim::FaultKinds, the limit table).
#pragma once

#include <string>

namespace tiltops::control {

// markdown: a part of docs/commands.md; else plain text for an 80-column terminal.
std::string OperatorLanguageReference(bool markdown);
std::string InstructorLanguageReference(bool markdown);

}  // namespace tiltops::control
