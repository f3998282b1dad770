// The one command queue. Storage and life cycle only: the session validates and executes.
// Ids are 1-based and never reused. Memory does not grow with the run (issue 10): a command
// closed and verified more than kRetention_s ago is retired (handed to a sink that writes
// it to commands.csv and is already in the journal) and only its counts stay in memory.
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "control/command.hpp"

namespace tiltops::control {

class CommandQueue {
 public:
  // As long as the telemetry window (control/telemetry_history.hpp): the console's history
  // and procedures' `schedule.list` see every command of the last two days.
  static constexpr double kRetention_s = 50 * 3600.0;

  // Counts over every command ever added (retired or not), for the summary.
  struct Tally {
    int total = 0;
    std::array<int, 6> by_state{};                  // CommandState
    std::array<int, 4> by_source_excluding_pitch{};  // CommandSource, routine pitch updates left out
    std::array<int, 4> by_verification{};           // VerificationState
  };

  int Add(Command c);  // assigns the id
  // Moves a command along its life cycle, stamping the time of the transition.
  void Transition(int id, CommandState state, double t, std::string reason = {});
  // nullptr for an id never issued or already retired.
  Command* Find(int id);
  const Command* Find(int id) const;
  // The commands in memory, in id order: every open one, and every closed one younger than
  // the retention (and any closed one behind the oldest open command).
  const std::deque<Command>& retained() const { return commands_; }
  int last_id() const { return first_id_ + static_cast<int>(commands_.size()) - 1; }
  int first_retained_id() const { return first_id_; }
  // Retires, oldest first, the commands at the front that are closed, not waiting for
  // verification, and closed before `t_before`; `sink` sees each one first.
  void Retire(double t_before, const std::function<void(const Command&)>& sink);
  // Every command ever added, retired or retained.
  Tally Count() const;

  // Open commands, soonest first (by t_tag, then id).
  std::vector<const Command*> Upcoming() const;
  // The same order without a copy: ids of the open commands.
  const std::vector<int>& open_ids() const { return open_; }
  // The earliest time an open command needs attention (its tag when planned, its
  // execution time when sent); kNever when none.
  double NextEventTime(double uplink_delay_s) const;

  void Hold(Axis a, bool on) { held_[static_cast<size_t>(a)] = on; }
  bool held(Axis a) const { return held_[static_cast<size_t>(a)]; }
  // Issue 29: the procedure that owns an axis (empty: none). While it does, the axis'
  // automatic commands from anyone else (the ground loop, another procedure) are cancelled
  // when due, as on a held axis; the operator's still go.
  void Claim(Axis a, std::string holder) { claimant_[static_cast<size_t>(a)] = std::move(holder); }
  const std::string& claimant(Axis a) const { return claimant_[static_cast<size_t>(a)]; }
  // Why an automatic command `c` is not sent now (a hold or another's claim), empty: it is.
  std::string Suspension(const Command& c) const;

 private:
  std::deque<Command> commands_;  // ids first_id_, first_id_ + 1, ...
  int first_id_ = 1;
  Tally retired_;
  // Ids of the open commands, kept in Upcoming's order (t_tag, then id) as they are added:
  // the hot path never scans closed ones and never sorts (a tag never changes).
  std::vector<int> open_;
  // NextEventTime's answer until a command is added or moves on (several calls a frame).
  mutable double next_event_t_ = 0.0, next_event_delay_s_ = -1.0;
  mutable bool next_event_valid_ = false;
  std::array<bool, kAxisCount> held_{};
  std::array<std::string, kAxisCount> claimant_{};
};

void AddTo(CommandQueue::Tally& tally, const Command& c);

}  // namespace tiltops::control
