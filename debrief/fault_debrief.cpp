#include "debrief/fault_debrief.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace tiltops::debrief {
namespace {

const std::vector<std::string> kAttitudeAxes = {"pivot", "torquer", "pitch"};

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

std::string AxisOfCommandKind(const std::string& kind) {
  if (kind == "pivot_pair" || kind == "pivot_step") return "pivot";
  if (kind == "torquer") return "torquer";
  if (kind == "pitch_bias" || kind == "pitch_ref") return "pitch";
  return {};
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// "... → procedure NAME": the procedure an alarm names (control/detection), empty if none.
std::string ProcedureNamed(const std::string& alarm_text) {
  const std::string mark = "→ procedure ";
  const size_t at = alarm_text.rfind(mark);
  if (at == std::string::npos) return {};
  std::string name = alarm_text.substr(at + mark.size());
  const size_t end = name.find_first_of(" \t(;,");
  return end == std::string::npos ? name : name.substr(0, end);
}

void Take(Extent& e, double v, double t) {
  if (std::isnan(v)) return;
  ++e.rows;
  if (std::isnan(e.max_abs) || std::abs(v) > e.max_abs) {
    e.max_abs = std::abs(v);
    e.at_s = t;
  }
}

}  // namespace

std::vector<std::string> InputAxes(const std::string& line, const std::vector<CommandRecord>& commands) {
  std::vector<std::string> w = Words(line);
  if (w.empty() || w[0][0] == '#') return {};
  if (w[0] == "insert" && w.size() > 2) {  // insert TIME COMMAND: COMMAND's axes
    std::string command;
    for (size_t i = 2; i < w.size(); ++i) command += (i > 2 ? " " : "") + w[i];
    return InputAxes(command, commands);
  }
  const std::string& v = w[0];
  if (v == "hold" || v == "release") {
    if (w.size() < 2) return {};
    if (w[1] == "all") return {"any"};
    return {w[1]};
  }
  if (v == "pivot" || v == "pivot_step" || v == "pivot_pair") return {"pivot"};
  if (v == "schedule" && w.size() > 1 && w[1] == "pivot") return {"pivot"};
  if (v == "torquer") return {"torquer"};
  if (v == "pitch" || v == "pitch_bias") return {"pitch"};
  if (v == "cancel" && w.size() > 1) {
    int id = 0;
    const auto [end, ec] = std::from_chars(w[1].data(), w[1].data() + w[1].size(), id);
    if (ec != std::errc() || end != w[1].data() + w[1].size()) return {};
    for (const CommandRecord& c : commands) {
      if (c.id == id) {
        const std::string axis = AxisOfCommandKind(c.kind);
        return axis.empty() ? std::vector<std::string>{} : std::vector<std::string>{axis};
      }
    }
  }
  return {};
}

std::vector<std::string> FaultAxes(const std::string& kind) {
  if (StartsWith(kind, "pivot_")) return {"pivot"};
  if (StartsWith(kind, "torquer_") || kind == "geomagnetic_disturbance") return {"torquer"};
  if (kind == "wheel_torque_degradation") return {"pitch"};
  if (StartsWith(kind, "earth_sensor_") || kind == "sensor_intrusion") return kAttitudeAxes;
  return {"any"};  // telemetry_gap, uplink_*: whatever the operator commands
}

Impact ImpactOver(const std::vector<TelemetryRecord>& rows, double t0, double t1) {
  Impact m;
  for (const TelemetryRecord& r : rows) {
    if (r.t_s < t0 || r.t_s > t1) continue;
    ++m.rows;
    Take(m.roll, r.roll_err, r.t_s);
    Take(m.pitch, r.pitch_err, r.t_s);
    Take(m.yaw, r.yaw_err, r.t_s);
    Take(m.eirp_loss, r.eirp_loss_dB, r.t_s);
    if (!std::isnan(r.stations_down)) {
      if (std::isnan(m.stations_down_max) || r.stations_down > m.stations_down_max) m.stations_down_max = r.stations_down;
      if (r.stations_down > 0) ++m.station_rows_down;
    }
  }
  return m;
}

std::vector<FaultDebrief> DebriefFaults(const SessionRecord& record) {
  std::vector<FaultDebrief> out;
  // The instructor's faults in id order are its injecting lines in order (a clear is not one;
  // a refused line is not journaled).
  std::vector<const TimedLine*> injecting;
  for (const TimedLine& l : record.instructor_inputs) {
    const std::vector<std::string> w = Words(l.text);
    if (!(w.size() >= 2 && (w[1] == "clear" || w[1] == "list"))) injecting.push_back(&l);
  }
  std::size_t next_injecting = 0;
  for (const FaultRecord& f : record.faults) {
    FaultDebrief d;
    d.fault = f;
    if (f.origin == "instructor" && next_injecting < injecting.size()) d.injected_line = injecting[next_injecting++]->text;
    d.axes = FaultAxes(f.kind);
    for (const FaultEventRecord& e : record.fault_events) {
      if (e.fault_id == f.id) {
        d.injected_s = e.t_s;  // the first: "scheduled by ORIGIN"
        break;
      }
    }
    const double onset = f.start_s;
    d.open = std::isnan(f.end_s) || f.end_s > record.end_s;
    d.end_s = std::isnan(f.end_s) ? record.end_s : std::min(f.end_s, std::max(record.end_s, onset));
    if (std::isnan(onset)) {
      out.push_back(std::move(d));
      continue;
    }
    for (const TimedLine& a : record.alarms) {
      if (a.t_s >= onset) {
        d.alarm = &a;
        d.detection_s = a.t_s - onset;
        break;
      }
    }
    if (d.alarm != nullptr) {
      // The first alarm at or after the onset that names a procedure calls for the recovery.
      const TimedLine* calling = nullptr;
      for (const TimedLine& a : record.alarms) {
        if (a.t_s >= onset && a.t_s <= d.end_s && !ProcedureNamed(a.text).empty()) {
          calling = &a;
          break;
        }
      }
      if (calling != nullptr) {
        d.procedure = ProcedureNamed(calling->text);
        for (const TimedLine& e : record.procedure_events) {
          if (e.source != d.procedure || e.t_s < calling->t_s) continue;
          if (std::isnan(d.recovery_start_s)) d.recovery_start_s = e.t_s;
          d.recovery_end_s = e.t_s;
          if (StartsWith(e.text, "procedure finished") || StartsWith(e.text, "procedure failed") ||
              StartsWith(e.text, "procedure aborted")) {
            d.recovery_end_text = e.text;
            break;
          }
        }
        if (!std::isnan(d.recovery_start_s) && d.recovery_end_text.empty()) {
          d.recovery_end_text = "still running at the journal's end (its last event)";
        }
        if (!std::isnan(d.recovery_start_s)) {
          for (const CheckRecord& c : record.checks) {
            if (c.procedure == d.procedure && c.t_s >= d.recovery_start_s && c.t_s <= d.recovery_end_s) {
              d.checks.push_back(&c);
            }
          }
        }
      }
    }
    for (const TimedLine& in : record.operator_inputs) {
      if (in.t_s < onset) continue;
      const std::vector<std::string> axes = InputAxes(in.text, record.commands);
      const bool on_axis = std::any_of(axes.begin(), axes.end(), [&](const std::string& a) {
        return a == "any" || d.axes.front() == "any" || std::find(d.axes.begin(), d.axes.end(), a) != d.axes.end();
      });
      // Starting the recovery the alarm called for (`proc run NAME`) is a response too.
      const std::vector<std::string> w = Words(in.text);
      const bool starts_recovery = !d.procedure.empty() && w.size() >= 3 && w[0] == "proc" && w[1] == "run" &&
                                   (w[2] == d.procedure || w[2].ends_with("/" + d.procedure + ".lua") ||
                                    w[2] == d.procedure + ".lua");
      if (on_axis || starts_recovery) {
        d.response = &in;
        d.response_s = in.t_s - onset;
        if (d.alarm != nullptr) d.response_after_alarm_s = in.t_s - d.alarm->t_s;
        break;
      }
    }
    d.during = ImpactOver(record.telemetry, onset, d.end_s);
    const double length = std::max(d.end_s - onset, 0.0);
    d.before = ImpactOver(record.telemetry, std::max(0.0, onset - length), onset - 1e-9);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace tiltops::debrief
