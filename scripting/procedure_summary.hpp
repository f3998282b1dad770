// Internal to scripting/: the procedure's member of summary.json.
#pragma once

#include <nlohmann/json.hpp>

#include "scripting/procedure_api.hpp"

namespace tiltops::scripting {

// The value of summary.json's "procedure" member: {name, path, state, stop, error, traceback,
// line, commands_sent, checks, steps, prompts}, or null before any Start.
nlohmann::ordered_json ProcedureSummaryOf(const EngineState& e);

}  // namespace tiltops::scripting
