// The one command queue. Storage and life cycle only: the session validates and executes.
// Ids are 1-based and never reused; closed commands stay (commands.csv lists them all).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "control/command.hpp"

namespace tiltops::control {

class CommandQueue {
 public:
  int Add(Command c);  // assigns the id
  // Moves a command along its life cycle, stamping the time of the transition.
  void Transition(int id, CommandState state, double t, std::string reason = {});
  Command* Find(int id);
  const Command* Find(int id) const;
  const std::vector<Command>& all() const { return commands_; }

  // Open commands, soonest first (by t_tag, then id).
  std::vector<const Command*> Upcoming() const;
  // The earliest time an open command needs attention (its tag when planned, its
  // execution time when sent); kNever when none.
  double NextEventTime(double uplink_delay_s) const;

  void Hold(Axis a, bool on) { held_[static_cast<size_t>(a)] = on; }
  bool held(Axis a) const { return held_[static_cast<size_t>(a)]; }

 private:
  std::vector<Command> commands_;
  std::vector<int> open_;  // ids of open commands (the hot path never scans closed ones)
  std::array<bool, kAxisCount> held_{};
};

}  // namespace tiltops::control
