#include "station/console_host.hpp"

#include <unistd.h>

#include <memory>
#include <string>

#include "console/console_session.hpp"
#include "station/station_host.hpp"

namespace tiltops::station {
namespace {

class HostCompanion final : public console::LoopCompanion {
 public:
  HostCompanion(console::ConsoleSession& session, AccessPolicy policy)
      : host_(session, SocketPathFor(session.options().out_dir), std::move(policy)) {}
  void Wait(int terminal_fd, int timeout_ms) override { (void)host_.Poll(timeout_ms, terminal_fd); }
  std::string host_user() const override { return UserName(::getuid()); }

 private:
  StationHost host_;
};

}  // namespace

console::CompanionFactory HostStations(AccessPolicy policy) {
  return [policy = std::move(policy)](console::ConsoleSession& session) -> std::unique_ptr<console::LoopCompanion> {
    return std::make_unique<HostCompanion>(session, policy);
  };
}

}  // namespace tiltops::station
