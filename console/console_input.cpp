// What the operator types into the console: the : line (console words, operator lines,
// their confirmations), the / search, the dialogs (confirmations, the procedure's
// prompts, a row's full record). The frame and the hotkeys are in console_controller.cpp.
#include <algorithm>
#include <sstream>
#include <vector>

#include "console/console_controller.hpp"
#include "console/record_view.hpp"
#include "console/search.hpp"
#include "console/service_view.hpp"
#include "control/instructor_language.hpp"
#include "control/operator_language.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::console {
namespace {

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

}  // namespace

HandlerResult ConsoleController::HandleLineKey(int k) {
  const bool search = search_line_.open();
  CommandLine& l = search ? search_line_ : line_;
  switch (l.HandleKey(k)) {
    case CommandLine::Action::kNone: break;
    case CommandLine::Action::kCancel: l.Close(); break;
    case CommandLine::Action::kSubmit: {
      const std::string text = Trim(l.text());
      if (text.empty()) {
        l.Close();
        break;
      }
      if (search) {
        l.AddHistory(text);
        l.Close();
        StartSearch(text);
        break;
      }
      if (ConsoleCommand(text)) break;
      SubmitLine(text, true);
      break;
    }
  }
  return quit_ ? kQuit : kRedraw;
}

void ConsoleController::LineError(const std::string& line, const std::string& error) {
  // As vim: the line closes with the error on the status line; : then Up brings it back.
  line_.AddHistory(line);
  line_.Close();
  Message(line + ": " + ScreenTimes(error) + "  (: then Up to edit)", true);
}

bool ConsoleController::ConsoleCommand(const std::string& text) {
  std::istringstream in(text);
  std::string verb, arg, more;
  in >> verb >> arg >> more;
  auto done = [&] {
    line_.AddHistory(text);
    line_.Close();
  };
  if (verb == "help" || verb == "?") {
    done();
    help_open_ = true;
    help_scroll_ = 0;
    return true;
  }
  // issue 28: `limit`, `limit list`, `limit NAME` open the Limits view (a table does not fit
  // the status line); `limit NAME yellow|red VALUE` is the operator language's.
  if ((verb == "limit" || verb == "limits") && more.empty() &&
      (arg.empty() || arg == "list" || control::FindLimit(arg).has_value())) {
    done();
    OpenLimits(arg == "list" ? std::string() : arg);
    return true;
  }
  if (verb == "quit" || verb == "q" || verb == "exit") {
    done();
    RequestQuit();
    return true;
  }
  if (verb == "rewind") {  // issue 11: console_rewind.cpp
    Rewind(text, more.empty() ? arg : std::string());
    return true;
  }
  if (verb == "warp") {
    if (!Permit(Request::kClock, text)) {
      done();
      return true;
    }
    if (arg == "next") {
      done();
      Reply(core_->RunToNextCommand());
      return true;
    }
    char* end = nullptr;
    const double w = std::strtod(arg.c_str(), &end);
    if (arg.empty() || *end != '\0' || !(w >= 1.0 && w <= 100000.0) || !more.empty()) {
      LineError(text, "warp needs a number from 1 to 100000, or next");
      return true;
    }
    done();
    Reply(core_->SetWarp(w));
    return true;
  }
  if (verb == "window") {
    try {
      const double s = scripting::ParseDuration(arg);
      const auto it = std::find(kChartWindows_s.begin(), kChartWindows_s.end(), s);
      if (it == kChartWindows_s.end() || !more.empty()) throw std::invalid_argument("bad window");
      ui_.chart_window = static_cast<int>(it - kChartWindows_s.begin());
      done();
    } catch (const std::invalid_argument&) {
      LineError(text, "window needs one of 1h, 3h, 6h, 12h, 1d, 2d");
    }
    return true;
  }
  return false;
}

namespace {

// Issue 29: what a line asks of the session: the instructor's lines, the clock's (a mark
// names a point of the clock to rewind to) and the operator's.
Request RequestOf(const std::string& line) {
  if (control::IsInstructorLine(line)) return Request::kInstruct;
  const std::vector<std::string> w = Words(line);
  if (!w.empty() && w[0] == "mark") return Request::kClock;
  return Request::kOperate;
}

}  // namespace

bool ConsoleController::Permit(Request r, const std::string& what) {
  if (Allows(who_.role, r)) return true;
  const std::string role(RoleName(who_.role));
  if (who_.role == Role::kSolo) {
    Message(what + ": " + std::string(RequestName(r)) + " is for instructors only (start with tiltops --instructor)",
            true);
  } else {
    Message(what + ": refused, " + std::string(RequestName(r)) + " is not an " + role + "'s", true);
  }
  // The journal's events keep who asked for what (and the operator's log shows it).
  live_session().Log(control::EventKind::kInfo, "station",
                "refused " + std::string(RequestName(r)) + " from " + (who_.user.empty() ? role : who_.user + " (" + role + ")") +
                    (who_.station.empty() ? std::string() : " at station " + who_.station) + ": " + what);
  dirty_ = true;
  return false;
}

void ConsoleController::SubmitLine(const std::string& line, bool from_line) {
  if (!Permit(RequestOf(line), line)) {
    if (from_line) {
      line_.AddHistory(line);
      line_.Close();
    }
    return;
  }
  const std::vector<std::string> w = Words(line);
  if (w.size() == 2 && w[0] == "proc" && w[1] == "abort") {
    // The same question as the x key asks.
    if (from_line) {
      line_.AddHistory(line);
      line_.Close();
    }
    ConfirmAbort();
    return;
  }
  // Empty when the line does not parse or the session would refuse it: it runs at once
  // and the reason is shown (never "send it?" first and "rejected" after).
  const std::string confirm = control::ConfirmationNeeded(live_session(), line, core_->engine()->ControlFor(line));
  if (!confirm.empty()) {
    pending_line_ = line;
    pending_from_line_ = from_line;
    dialog_ = DialogKind::kConfirmCommand;
    dialog_model_ = {};
    dialog_model_.title = "Confirm";
    dialog_model_.text = line + "\n\n" + confirm;
    dialog_model_.footer = "[y] send it   [n] do not";
    dialog_model_.style = Style::kAlarm;
    return;
  }
  RunOperatorLine(line, from_line);
}

void ConsoleController::RunOperatorLine(const std::string& line, bool from_line) {
  // Issue 29: the one gate every line that reaches the session passes (keys, the : line,
  // answers, confirmations).
  const Request request = RequestOf(line);
  if (!Permit(request, line)) return;
  if (request == Request::kInstruct) return RunInstructorLine(line, from_line);  // issue 11
  const control::Session::InputOrigin origin(live_session(), {who_.station, who_.user, std::string(RoleName(who_.role))});
  const size_t inputs = live_session().operator_inputs().size();
  const control::OperatorResult r = control::ExecuteOperatorLine(live_session(), line, core_->engine()->ControlFor(line));
  // Issue 28: every input the operator typed is in operator.txt and the journal's inputs; one
  // that did not run (it did not parse) as a comment, which a replay reads and skips.
  if (!r.ok && live_session().operator_inputs().size() == inputs) {
    live_session().RecordOperatorInput(control::NotRunComment(line, r.message));
  }
  if (r.ok) {
    if (from_line) {
      line_.AddHistory(line);
      line_.Close();
    }
    Message(line + ": " + ScreenTimes(r.message));
  } else {
    // As a headless run records it, so events.csv tells the same story.
    live_session().Log(control::EventKind::kError, "operator", line + ": " + r.message);
    if (from_line) {
      LineError(line, r.message);
    } else {
      Message(line + ": " + ScreenTimes(r.message), true);
    }
  }
  WatchEvents();
  dirty_ = true;
}

void ConsoleController::ConfirmAbort() {
  if (!procedure_active()) {
    Message("no procedure is running", true);
    return;
  }
  dialog_ = DialogKind::kConfirmAbort;
  dialog_model_ = {};
  dialog_model_.title = "Abort the procedure?";
  dialog_model_.text = "Abort " + core_->engine()->FocusedView().name +
                       "? It stops where it is; its commands already in the queue stay (cancel ID removes one).";
  dialog_model_.footer = "[y] abort   [n] keep it running";
  dialog_model_.style = Style::kAlarm;
}

void ConsoleController::RequestQuit() {
  if (own_ == nullptr) {  // a station detaches; the session goes on
    quit_ = true;
    return;
  }
  if (procedure_active()) {
    dialog_ = DialogKind::kConfirmQuit;
    dialog_model_ = {};
    dialog_model_.title = "Quit?";
    dialog_model_.text = "The procedure " + core_->engine()->FocusedView().name +
                         " is still running. Quit anyway? The run folder is written either way.";
    dialog_model_.footer = "[y] quit   [n] stay";
    return;
  }
  quit_ = true;
}

void ConsoleController::CheckPrompt() {
  if (!Allows(who_.role, Request::kOperate)) return;  // an observer answers nothing
  const std::optional<scripting::ProcedureView> open = PromptingView();  // issue 29: any procedure's
  if (dialog_ == DialogKind::kPrompt && (!open || open->prompt.key + "\n" + open->prompt.text != prompt_seen_)) {
    dialog_ = DialogKind::kNone;  // answered at another station
    dirty_ = true;
  }
  if (dialog_ != DialogKind::kNone) return;
  if (!open) {
    prompt_seen_.clear();
    return;
  }
  const scripting::ProcedureView& v = *open;
  const std::string id = v.prompt.key + "\n" + v.prompt.text;
  if (id == prompt_seen_) return;  // put aside with Esc: r brings it back
  dialog_ = DialogKind::kPrompt;
  dialog_model_ = {};
  dialog_model_.title = v.name + " asks";
  dialog_model_.text = v.prompt.text;
  dialog_model_.input = v.prompt.kind != "confirm";
  dialog_model_.answer = v.prompt.default_answer;
  dialog_model_.choices = v.prompt.kind != "confirm" ? v.prompt.choices : std::vector<std::string>{};
  dialog_model_.footer = !dialog_model_.input          ? "[y] yes   [n] no   Esc later (r)"
                         : dialog_model_.choices.empty() ? "Enter answers   Esc later (r)"
                                                         : "Enter answers   Tab/Up/Down choice   Esc later (r)";
  dialog_model_.style = Style::kWarn;
  prompt_seen_ = id;
  dirty_ = true;
}

void ConsoleController::AnswerPrompt(const std::string& answer) {
  const std::optional<scripting::ProcedureView> open = PromptingView();
  if (!open) return;
  const scripting::ProcedureView& v = *open;
  // Through the operator language like every other input: `answer KEY VALUE` is recorded in
  // operator.txt at this simulated time, so the headless replay answers the prompt then.
  RunOperatorLine(control::AnswerLine(v.prompt.key, answer), false);
  prompt_seen_.clear();  // still open (a refused answer): the dialog comes back
}

HandlerResult ConsoleController::HandleDialogKey(int k) {
  const DialogKind kind = dialog_;
  const bool yes = k == 'y' || k == 'Y';
  const bool no = k == 'n' || k == 'N' || k == key::kEscape;
  if (kind == DialogKind::kRecord) {
    if (k == key::kEscape || k == key::kEnter || k == 'q' || k == ' ') dialog_ = DialogKind::kNone;
    return kRedraw;
  }
  if (kind == DialogKind::kPrompt) {
    if (dialog_model_.input) {
      if (k == key::kEnter) {
        const std::string a = Trim(dialog_model_.answer);
        const std::vector<std::string>& c = dialog_model_.choices;
        if (!a.empty() && !c.empty() && std::find(c.begin(), c.end(), a) == c.end()) {
          Message("answer " + ChoicesLine(c) + " (Tab cycles)", true);  // the dialog stays: nothing recorded
          return kRedraw;
        }
        dialog_ = DialogKind::kNone;
        AnswerPrompt(a);
      } else if (k == key::kTab || k == key::kDown || k == key::kBackTab || k == key::kUp) {
        const int step = k == key::kTab || k == key::kDown ? 1 : -1;
        dialog_model_.answer = NextChoice(dialog_model_.choices, Trim(dialog_model_.answer), step);
      } else if (k == key::kEscape) {
        dialog_ = DialogKind::kNone;
        Message("the procedure is still asking: r answers");
      } else if (k == key::kBackspace) {
        const std::u32string u = DecodeUtf8(dialog_model_.answer);
        std::string s;
        for (size_t i = 0; i + 1 < u.size(); ++i) AppendUtf8(s, u[i]);
        dialog_model_.answer = s;
      } else if (k >= 0x20 && k < key::kNamed) {
        AppendUtf8(dialog_model_.answer, static_cast<char32_t>(k));
      }
      return kRedraw;
    }
    if (yes || k == 'n' || k == 'N') {
      dialog_ = DialogKind::kNone;
      AnswerPrompt(yes ? "yes" : "no");
    } else if (k == key::kEscape) {
      dialog_ = DialogKind::kNone;
      Message("the procedure is still asking: r answers");
    }
    return kRedraw;
  }
  if (!yes && !no && k != key::kEnter) return kHandled;  // y or n (Enter = the default: no)
  dialog_ = DialogKind::kNone;
  switch (kind) {
    case DialogKind::kConfirmCommand:
      if (yes) {
        RunOperatorLine(pending_line_, pending_from_line_);
      } else {
        // Answered no: nothing is sent and the line closes (keys typed next are keys again);
        // Up on the : line brings the text back to edit.
        if (pending_from_line_) {
          line_.AddHistory(pending_line_);
          line_.Close();
        }
        Message("not sent: " + pending_line_ + "  (: then Up recalls it)");
      }
      break;
    case DialogKind::kConfirmQuit:
      if (yes) quit_ = true;
      break;
    case DialogKind::kConfirmAbort:
      if (yes) {
        RunOperatorLine("proc abort", false);
      } else {
        Message("the procedure keeps running");
      }
      break;
    case DialogKind::kOfferProcedure:  // issue 29 (procedure_offer.cpp)
      if (yes) {
        RunOperatorLine("proc run " + offered_procedure_, false);
      } else {
        Message(offered_procedure_ + " not started (: proc run " + offered_procedure_ + " starts it)");
      }
      break;
    default: break;
  }
  return quit_ ? kQuit : kRedraw;
}

// --------------------------------------------------------------------------- rows

void ConsoleController::ShowRecord() {
  const Panel p = ui_.focus;
  const int i = metrics_.selected[static_cast<size_t>(p)];
  std::string text;
  switch (p) {
    case Panel::kSchedule:
      if (i >= 0 && i < static_cast<int>(last_vm_->schedule.size())) {
        text = CommandRecordText(live_session(), last_vm_->schedule[static_cast<size_t>(i)].id);
      }
      break;
    case Panel::kHistory:
      if (i >= 0 && i < static_cast<int>(last_vm_->history.size())) {
        text = CommandRecordText(live_session(), last_vm_->history[static_cast<size_t>(i)].id);
      }
      break;
    case Panel::kLog:
      if (i >= 0 && i < static_cast<int>(last_vm_->log.size())) {
        const LogRow& row = last_vm_->log[static_cast<size_t>(i)];
        // Issue 29: an alarm that names its recovery procedure offers it.
        if (const std::string name = SuggestedProcedureIn(row.text); !name.empty()) {
          OfferProcedure(name, row.time + "  " + row.text);
          return;
        }
        text = LogRecordText(row);
      }
      break;
    case Panel::kProcedure: text = ProcedureRecordText(last_vm_->procedure); break;
    case Panel::kService: text = ServiceRecordText(last_vm_->service); break;  // issue 14
  }
  if (text.empty()) {
    Message(std::string("no row to show in the ") + PanelName(p) + " panel", true);
    return;
  }
  dialog_ = DialogKind::kRecord;
  dialog_model_ = {};
  dialog_model_.title = std::string(PanelName(p)) + ": the full record";
  dialog_model_.text = text;
  dialog_model_.footer = "Esc or Enter closes";
  dialog_model_.style = Style::kTitle;
}

void ConsoleController::StartSearch(const std::string& pattern) {
  search_ = {};
  search_.pattern = pattern;
  search_.panel = ui_.focus == Panel::kHistory ? Panel::kHistory : Panel::kLog;
  Focus(search_.panel);
  // From what is on screen now, towards older rows (the newest match first).
  const auto i = static_cast<size_t>(search_.panel);
  const int visible = std::max(1, metrics_.visible[i]);
  long from = 0;
  if (search_.panel == Panel::kLog) {
    from = static_cast<long>(LogReach(live_session())) - 1 - ui_.scroll[i];
  } else {
    from = ui_.scroll[i];
  }
  (void)visible;
  StepSearch(0, from);
}

void ConsoleController::StepSearch(int direction) {
  if (!search_active()) return;
  StepSearch(direction, -2);
}

void ConsoleController::StepSearch(int direction, long from) {
  const auto i = static_cast<size_t>(search_.panel);
  const int visible = std::max(1, metrics_.visible[i]);
  std::vector<std::string> texts;
  long found = -1, current = -1;
  if (search_.panel == Panel::kLog) {
    // Oldest first: older is a smaller index.
    const std::vector<LogRow> rows = BuildLogRows(live_session(), LogReach(live_session()));
    texts.reserve(rows.size());
    for (size_t k = 0; k < rows.size(); ++k) {
      texts.push_back(SearchText(rows[k]));
      if (rows[k].seq == search_.log_seq) current = static_cast<long>(k);
    }
    if (from == -2) from = current < 0 ? static_cast<long>(rows.size()) - 1 : current - direction;
    found = FindRow(texts, search_.pattern, from, direction >= 0 ? -1 : +1);
    if (found >= 0) {
      search_.log_seq = rows[static_cast<size_t>(found)].seq;
      ui_.highlight_log_seq = search_.log_seq;
      ui_.scroll[i] = static_cast<int>(std::max(0L, static_cast<long>(rows.size()) - 1 - found - visible / 2));
    }
  } else {
    // Newest first: older is a larger index.
    const std::vector<HistoryRow> rows = BuildHistoryRows(live_session(), live_session().queue().retained().size() + static_cast<size_t>(live_session().queue().first_retained_id()));
    texts.reserve(rows.size());
    for (size_t k = 0; k < rows.size(); ++k) {
      texts.push_back(SearchText(rows[k]));
      if (rows[k].id == search_.history_id) current = static_cast<long>(k);
    }
    if (from == -2) from = current < 0 ? 0 : current + direction;
    found = FindRow(texts, search_.pattern, from, direction >= 0 ? +1 : -1);
    if (found >= 0) {
      search_.history_id = rows[static_cast<size_t>(found)].id;
      ui_.highlight_history_id = search_.history_id;
      ui_.scroll[i] = static_cast<int>(std::max(0L, found - visible / 2));
    }
  }
  const long count = CountMatches(texts, search_.pattern);
  const std::string where = search_.panel == Panel::kLog ? "log" : "history";
  if (found < 0) {
    const bool none = count == 0;
    Message("/" + search_.pattern + ": " +
                (none ? "not found in the " + where
                      : std::string(direction < 0 ? "no newer match" : "no older match") + " (" +
                            std::to_string(count) + " in the " + where + ")"),
            true);
    if (none) {
      search_ = {};
      ui_.highlight_log_seq = -1;
      ui_.highlight_history_id = 0;
    }
    return;
  }
  // Which match this is, counted from the newest.
  long rank = 0;
  if (search_.panel == Panel::kLog) {
    for (long k = static_cast<long>(texts.size()) - 1; k >= found; --k) rank += ContainsIgnoringCase(texts[static_cast<size_t>(k)], search_.pattern) ? 1 : 0;
  } else {
    for (long k = 0; k <= found; ++k) rank += ContainsIgnoringCase(texts[static_cast<size_t>(k)], search_.pattern) ? 1 : 0;
  }
  Message("/" + search_.pattern + ": match " + std::to_string(rank) + " of " + std::to_string(count) + " in the " +
          where + " (n older, N newer, Enter shows it, Esc ends)");
}

}  // namespace tiltops::console
