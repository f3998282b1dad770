// `tiltops help [TOPIC] [--markdown]`: the reference pages, printed from the code that defines
// what they document (the binding tables, the schema, the languages' word tables).
#pragma once

namespace tiltops::cli {

// argv[1] is "help". Returns the exit code; an unknown topic throws std::invalid_argument
// naming the known ones (exit 2).
int RunHelpCommand(int argc, char** argv);

}  // namespace tiltops::cli
