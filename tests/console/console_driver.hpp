// The console driven without a terminal, for the console's tests: the options of the
// default scenario (with or without the daily plan), typing keys, and the screen as text.
#pragma once

#include <string>

#include "console/canvas.hpp"
#include "console/console_controller.hpp"
#include "console/keys.hpp"

namespace tiltops::console::testing_driver {

inline bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

inline ConsoleOptions Options(bool procedure) {
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = !procedure;
  if (procedure) o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/daily_plan.lua";
  return o;
}

inline void Type(ConsoleController& c, const std::string& text) {
  for (const char ch : text) c.HandleKey(ch == '\n' ? key::kEnter : static_cast<unsigned char>(ch));
}

inline std::string Screen(ConsoleController& c, int w = 100, int h = 30) {
  Canvas canvas(w, h);
  c.Render(canvas);
  return canvas.Text();
}

}  // namespace tiltops::console::testing_driver
