// `tiltops help api` and docs/procedures.md: the procedure API's reference, printed from the
// tables that bind it (api_*.cpp's ApiFunction rows, the prelude's docs, the base functions
// and libraries of procedure_api.cpp, the command handle's fields and methods).
#pragma once

#include <string>

namespace tiltops::scripting {

// markdown: docs/procedures.md; else plain text for an 80-column terminal.
std::string ProcedureApiReference(bool markdown);

}  // namespace tiltops::scripting
