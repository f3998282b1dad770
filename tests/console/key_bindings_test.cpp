// Facts about console/key_bindings.cpp, the console's one action table: every key that
// is bound does what the help says it does. Each row's key is pressed in a real console
// (ConsoleController, no terminal) and its effect observed; the help text of that row
// must name that effect. The ? page and the status line are generated from the table.
#include "console/key_bindings.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "console/command_line.hpp"
#include "console/console_controller.hpp"
#include "console/help_view.hpp"
#include "console/keys.hpp"
#include "console/screen_view.hpp"
#include "control/operator_language.hpp"

namespace tiltops::console {
namespace {

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

ConsoleOptions Options(bool procedure, bool instructor = false, const std::string& proc = "daily_plan.lua") {
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = !procedure;
  if (procedure) o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/" + proc;
  o.warp = 60.0;
  o.instructor = instructor;
  return o;
}

void Render(ConsoleController& c, int w = 100, int h = 30) {
  Canvas canvas(w, h);
  c.Render(canvas);
}

void Type(ConsoleController& c, const std::string& text) {
  for (const char ch : text) c.HandleKey(ch == '\n' ? key::kEnter : static_cast<unsigned char>(ch));
}

// What pressing `key` must do, checked on a console made for it; `words`: what the
// row's help must say for that.
struct Expectation {
  std::vector<std::string> words;
  bool procedure = false;    // the console runs the daily plan
  bool instructor = false;
  std::function<void(ConsoleController&)> setup;  // before the key
  std::function<void(ConsoleController&, int key, HandlerResult)> check;
};

std::map<Action, Expectation> Expectations() {
  std::map<Action, Expectation> e;
  e[Action::kPauseResume] = {{"pause", "resume"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                               EXPECT_EQ(c.ui().mode, RunMode::kPaused);
                             }};
  e[Action::kFaster] = {{"faster", "warp"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                          EXPECT_GT(c.ui().warp, 60.0);
                        }};
  e[Action::kSlower] = {{"slower"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                          EXPECT_LT(c.ui().warp, 60.0);
                        }};
  e[Action::kRunToNext] = {{"next command", "pause"}, true, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                             EXPECT_EQ(c.ui().mode, RunMode::kToNextCommand);
                             EXPECT_EQ(c.ui().run_to_s, c.session().NextCommandTime());
                           }};
  e[Action::kCommandLine] = {{"command line"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                               EXPECT_TRUE(c.line().open());
                               EXPECT_EQ(c.line().prompt(), U':');
                             }};
  e[Action::kSearch] = {{"search", "log", "history"}, false, false, nullptr,
                        [](ConsoleController& c, int, HandlerResult) {
                          EXPECT_TRUE(c.search_line().open());
                          EXPECT_EQ(c.search_line().prompt(), U'/');
                          EXPECT_FALSE(c.line().open());
                        }};
  e[Action::kHistorySearch] = {{"search the command history backwards", "Enter takes", "Esc"}, false, false, nullptr,
                               [](ConsoleController& c, int, HandlerResult) {  // issue 11
                                 EXPECT_TRUE(c.line().open());
                                 EXPECT_EQ(c.line().prompt(), U':');
                                 EXPECT_TRUE(c.line().reverse_search().active());
                               }};
  // n and N after a search for "planned" (every command's creation is logged).
  const auto searched = [](ConsoleController& c) {
    Render(c);
    Type(c, "/planned\n");
    ASSERT_TRUE(c.search_active()) << c.message();
  };
  e[Action::kSearchOlder] = {{"next match", "older"}, true, false, searched,
                             [](ConsoleController& c, int, HandlerResult) {
                               EXPECT_TRUE(Contains(c.message(), "match 2 of")) << c.message();
                             }};
  e[Action::kSearchNewer] = {{"previous match", "newer"}, true, false,
                             [searched](ConsoleController& c) {
                               searched(c);
                               c.HandleKey('n');
                               c.HandleKey('n');
                             },
                             [](ConsoleController& c, int, HandlerResult) {
                               EXPECT_TRUE(Contains(c.message(), "match 2 of")) << c.message();
                             }};
  e[Action::kFocusNext] = {{"next panel"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                             EXPECT_EQ(c.ui().focus, Panel::kHistory);
                           }};
  e[Action::kFocusPrevious] = {{"previous panel"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                                 EXPECT_EQ(c.ui().focus, Panel::kService);  // the last panel (issue 14 added it)
                               }};
  e[Action::kFocusPanel] = {{"schedule, history, log, procedure"}, false, false, nullptr,
                            [](ConsoleController& c, int key, HandlerResult) {
                              EXPECT_EQ(static_cast<int>(c.ui().focus), key - '1');
                            }};
  // Scrolling the schedule of the daily plan (more rows than an 80x24 panel shows): from
  // the middle, each key moves the way its name says.
  e[Action::kScroll] = {{"scroll", "focused panel"}, true, false,
                        [](ConsoleController& c) {
                          Render(c, 80, 24);
                          ASSERT_GT(c.metrics().rows[0], c.metrics().visible[0] + 2) << "the schedule must overflow";
                          c.HandleKey(key::kDown);
                          c.HandleKey(key::kDown);
                          ASSERT_EQ(c.ui().scroll[0], 2);
                        },
                        [](ConsoleController& c, int key, HandlerResult) {
                          const int s = c.ui().scroll[0];
                          switch (key) {
                            case key::kUp: EXPECT_EQ(s, 1); break;
                            case key::kDown: EXPECT_EQ(s, 3); break;
                            case key::kPageUp: EXPECT_EQ(s, 0); break;
                            case key::kPageDown: EXPECT_GT(s, 3); break;
                            case 'g':
                            case key::kHome: EXPECT_EQ(s, 0); break;
                            case 'G':
                            case key::kEnd: EXPECT_EQ(s, c.metrics().rows[0] - c.metrics().visible[0]); break;
                            default: ADD_FAILURE() << "unexpected scroll key " << key;
                          }
                        }};
  e[Action::kShowRecord] = {{"full record", "highlighted row"}, true, false, [](ConsoleController& c) { Render(c); },
                            [](ConsoleController& c, int, HandlerResult) {
                              ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kRecord);
                              EXPECT_TRUE(Contains(c.dialog_model().text, "time tag")) << c.dialog_model().text;
                              EXPECT_TRUE(Contains(c.dialog_model().text, "source: ")) << c.dialog_model().text;
                            }};
  e[Action::kWindowShorter] = {{"shorter"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                                 EXPECT_EQ(c.ui().chart_window, 0);
                               }};
  e[Action::kWindowLonger] = {{"longer"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                                EXPECT_EQ(c.ui().chart_window, 2);
                              }};
  e[Action::kAcknowledge] = {{"acknowledge", ":ack"}, false, false, nullptr,
                             [](ConsoleController& c, int, HandlerResult) {
                               ASSERT_FALSE(c.session().operator_inputs().empty());
                               EXPECT_EQ(c.session().operator_inputs().back().second, "ack");
                             }};
  e[Action::kProcedurePause] = {{"pause / resume the procedure"}, true, false, nullptr,
                                [](ConsoleController& c, int, HandlerResult) {
                                  EXPECT_TRUE(c.engine()->procedure_paused());
                                }};
  e[Action::kProcedureStep] = {{"step the paused procedure", ":proc step"}, true, false,
                               [](ConsoleController& c) { c.HandleKey('p'); },
                               [](ConsoleController& c, int, HandlerResult) {
                                 EXPECT_EQ(c.session().operator_inputs().back().second, "proc step");
                               }};
  e[Action::kProcedureAbort] = {{"abort the procedure", "confirming"}, true, false, nullptr,
                                [](ConsoleController& c, int, HandlerResult) {
                                  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kConfirmAbort);
                                  EXPECT_TRUE(c.engine()->active()) << "nothing aborted before the answer";
                                  c.HandleKey('y');
                                  EXPECT_FALSE(c.engine()->active());
                                  EXPECT_EQ(c.session().operator_inputs().back().second, "proc abort");
                                }};
  e[Action::kAnswerPrompt] = {{"answer the procedure's question"}, false, false, nullptr,
                              [](ConsoleController& c, int, HandlerResult) {
                                EXPECT_TRUE(c.message_error());
                                EXPECT_TRUE(Contains(c.message(), "not asking")) << c.message();
                              }};
  e[Action::kToggleTruth] = {{"truth", "instructor"}, false, true, nullptr, [](ConsoleController& c, int, HandlerResult) {
                               EXPECT_TRUE(c.ui().show_truth);
                             }};
  e[Action::kToggleInstructor] = {{"Instructor panel", "instructor mode"}, false, true, nullptr,
                                  [](ConsoleController& c, int, HandlerResult) {
                                    EXPECT_FALSE(c.ui().show_instructor) << "shown by default, the key hides it";
                                  }};
  e[Action::kLimits] = {{"Limits view", "every limit"}, false, false, nullptr,  // issue 28
                        [](ConsoleController& c, int, HandlerResult) { EXPECT_TRUE(c.limits_open()); }};
  e[Action::kHelp] = {{"this help"}, false, false, nullptr, [](ConsoleController& c, int, HandlerResult) {
                        EXPECT_TRUE(c.help_open());
                      }};
  e[Action::kRepaint] = {{"repaint"}, false, false, nullptr, [](ConsoleController&, int, HandlerResult r) {
                           EXPECT_NE(r & kResize, 0u) << "the terminal is told to repaint everything";
                         }};
  e[Action::kQuit] = {{"quit", "asks first while a procedure runs"}, true, false, nullptr,
                      [](ConsoleController& c, int, HandlerResult) {
                        EXPECT_FALSE(c.quit());
                        EXPECT_EQ(c.dialog(), ConsoleController::DialogKind::kConfirmQuit);
                      }};
  e[Action::kQuitNow] = {{"quit now"}, true, false, nullptr, [](ConsoleController& c, int, HandlerResult r) {
                           EXPECT_TRUE(c.quit()) << "no question, even with a procedure running";
                           EXPECT_NE(r & kQuit, 0u);
                         }};
  e[Action::kDismiss] = {{"clear the status message", "end a / search"}, true, false,
                         [](ConsoleController& c) {
                           Render(c);
                           Type(c, "/planned\n");
                           ASSERT_TRUE(c.search_active());
                         },
                         [](ConsoleController& c, int, HandlerResult) {
                           EXPECT_FALSE(c.search_active());
                           EXPECT_EQ(c.ui().highlight_log_seq, -1);
                         }};
  return e;
}

TEST(KeyBindings, EachBoundKeyDoesWhatItsHelpSays) {
  const std::map<Action, Expectation> expect = Expectations();
  for (const KeyBinding& row : KeyBindings()) {
    const auto it = expect.find(row.action);
    ASSERT_NE(it, expect.end()) << "no expectation for the row '" << row.keys_text << "': add what it must do";
    const Expectation& x = it->second;
    for (const std::string& w : x.words) {
      EXPECT_TRUE(Contains(row.help, w)) << "the help of '" << row.keys_text << "' (" << row.help << ") does not say '"
                                         << w << "'";
    }
    for (const int key : row.keys) {
      SCOPED_TRACE("key " + std::to_string(key) + " of row '" + row.keys_text + "'");
      ConsoleController c(Options(x.procedure, x.instructor));
      if (x.setup) x.setup(c);
      if (::testing::Test::HasFatalFailure()) return;
      // The dispatch goes through the table: the key reaches this row's action.
      ASSERT_EQ(ActionFor(key, c.search_active()), row.action);
      const HandlerResult r = c.HandleKey(key);
      x.check(c, key, r);
    }
  }
}

TEST(KeyBindings, NoKeyIsBoundTwiceInOneContext) {
  std::map<KeyContext, std::set<int>> seen;
  for (const KeyBinding& row : KeyBindings()) {
    EXPECT_FALSE(row.help.empty()) << row.keys_text;
    EXPECT_FALSE(row.keys.empty()) << row.keys_text;
    for (const int k : row.keys) EXPECT_TRUE(seen[row.context].insert(k).second) << "key " << k << " bound twice";
  }
  // While a search is active, n and N step through it; otherwise n runs to the next command.
  EXPECT_EQ(ActionFor('n', false), Action::kRunToNext);
  EXPECT_EQ(ActionFor('n', true), Action::kSearchOlder);
  EXPECT_EQ(ActionFor('N', false), std::nullopt);
  EXPECT_EQ(ActionFor('z', false), std::nullopt);
}

TEST(KeyBindings, TheHelpAndTheStatusLineAreGeneratedFromTheTable) {
  std::string help;
  for (const std::string& l : HelpLines(false)) help += l + "\n";
  for (const KeyBinding& row : KeyBindings()) {
    EXPECT_TRUE(Contains(help, row.keys_text)) << row.keys_text;
    EXPECT_TRUE(Contains(help, row.help)) << row.help;
  }
  for (const LineKeyHelp& k : CommandLineBindings()) EXPECT_TRUE(Contains(help, k.keys)) << k.keys;
  for (const std::string& w : control::OperatorCommandWords()) EXPECT_TRUE(Contains(help, "\n  " + w + " ")) << w;
  for (const std::string& w : ConsoleCommandWords()) EXPECT_TRUE(Contains(help, "\n  " + w + " ")) << w;
  EXPECT_TRUE(Contains(help, "node+")) << "the header's node+ is explained";

  // The status line: the rows with a hint, most important first, as wide as it fits.
  std::string expected;
  for (const KeyHint& h : StatusHints()) expected += (expected.empty() ? "" : "  ") + h.keys + " " + h.what;
  Canvas c(300, 1);
  DrawStatusLine(c, {0, 0, 300, 1}, "", false, GlyphsFor(true));
  EXPECT_EQ(c.RowText(0).substr(1, expected.size()), expected);
  const std::vector<KeyHint> hints = StatusHints();
  ASSERT_GE(hints.size(), 3u);
  EXPECT_EQ(hints[0].keys, "?");
  for (const KeyHint& h : hints) {
    const auto row = std::find_if(KeyBindings().begin(), KeyBindings().end(),
                                  [&](const KeyBinding& b) { return b.hint_keys == h.keys; });
    EXPECT_NE(row, KeyBindings().end()) << h.keys;
  }
}

}  // namespace
}  // namespace tiltops::console
