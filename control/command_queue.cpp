#include "control/command_queue.hpp"

#include <algorithm>

#include "sim/actuators.hpp"

namespace tiltops::control {

void AddTo(CommandQueue::Tally& tally, const Command& c) {
  ++tally.total;
  ++tally.by_state[static_cast<size_t>(c.state)];
  if (c.kind != CommandKind::kPitchReference) ++tally.by_source_excluding_pitch[static_cast<size_t>(c.source)];
  ++tally.by_verification[static_cast<size_t>(c.verification)];
}

int CommandQueue::Add(Command c) {
  c.id = last_id() + 1;
  commands_.push_back(std::move(c));
  next_event_valid_ = false;
  const Command& added = commands_.back();
  if (added.is_open()) {
    // After every open command with a tag <= its own (their ids are smaller).
    const auto at = std::upper_bound(open_.begin(), open_.end(), added.t_tag,
                                     [this](double t, int id) { return t < Find(id)->t_tag; });
    open_.insert(at, added.id);
  }
  return added.id;
}

void CommandQueue::Transition(int id, CommandState state, double t, std::string reason) {
  Command* c = Find(id);
  if (c == nullptr) return;
  next_event_valid_ = false;
  c->state = state;
  switch (state) {
    case CommandState::kPlanned: break;
    case CommandState::kArmed: c->t_armed = t; break;
    case CommandState::kSent: c->t_sent = t; break;
    case CommandState::kExecuted: c->t_executed = t; c->t_closed = t; break;
    case CommandState::kCancelled:
    case CommandState::kRejected: c->t_closed = t; break;
  }
  if (!reason.empty()) c->reason = std::move(reason);
  if (!c->is_open()) std::erase(open_, id);
}

Command* CommandQueue::Find(int id) {
  if (id < first_id_ || id > last_id()) return nullptr;
  return &commands_[static_cast<size_t>(id - first_id_)];
}

const Command* CommandQueue::Find(int id) const {
  return const_cast<CommandQueue*>(this)->Find(id);
}

void CommandQueue::Retire(double t_before, const std::function<void(const Command&)>& sink) {
  while (!commands_.empty()) {
    const Command& c = commands_.front();
    // `t_closed < t_before` is false for an open command (NaN).
    if (c.is_open() || c.verification == VerificationState::kPending || !(c.t_closed < t_before)) break;
    if (sink) sink(c);
    AddTo(retired_, c);
    commands_.pop_front();
    ++first_id_;
  }
}

CommandQueue::Tally CommandQueue::Count() const {
  Tally t = retired_;
  for (const Command& c : commands_) AddTo(t, c);
  return t;
}

std::vector<const Command*> CommandQueue::Upcoming() const {
  std::vector<const Command*> out;
  out.reserve(open_.size());
  for (int id : open_) out.push_back(Find(id));
  return out;
}

double CommandQueue::NextEventTime(double uplink_delay_s) const {
  if (next_event_valid_ && next_event_delay_s_ == uplink_delay_s) return next_event_t_;
  double next = sim::kNever;
  for (int id : open_) {
    const Command& c = *Find(id);
    if (c.state == CommandState::kPlanned || c.state == CommandState::kArmed) {
      next = std::min(next, c.t_tag);
    } else if (c.state == CommandState::kSent) {
      next = std::min(next, c.t_sent + uplink_delay_s);
    }
  }
  next_event_t_ = next;
  next_event_delay_s_ = uplink_delay_s;
  next_event_valid_ = true;
  return next;
}

}  // namespace tiltops::control

namespace tiltops::control {

std::string CommandQueue::Suspension(const Command& c) const {
  if (c.source == CommandSource::kOperator) return {};
  const Axis axis = AxisOf(c.kind);
  if (held(axis)) return "suspended: " + std::string(ToString(axis)) + " held by the operator";
  const std::string& owner = claimant(axis);
  if (!owner.empty() && c.origin != owner) {
    return "suspended: " + std::string(ToString(axis)) + " claimed by procedure " + owner;
  }
  return {};
}

}  // namespace tiltops::control
