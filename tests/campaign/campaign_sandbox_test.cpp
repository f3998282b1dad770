// Campaign files run in the procedures' sandbox (scripting/sandbox.hpp) under the same
// budget: a signal ends an endless one, and a finalizer is refused.
#include "campaign/campaign_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "scripting/lua_util.hpp"
#include "scripting/signal_guard.hpp"

namespace tiltops::campaign {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

TEST(CampaignSandbox, ASignalInterruptsACampaignFile) {
  const scripting::SignalGuard guard;
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(getpid(), SIGTERM);
  });
  const auto start = Clock::now();
  EXPECT_THROW(LoadCampaignString("while true do local s = string.rep('x', 100) end", "slow_campaign.lua"),
               scripting::Interrupted);
  sender.join();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.1);
}

TEST(CampaignSandbox, CampaignFilesRefuseFinalizers) {
  try {
    LoadCampaignString("setmetatable({}, {__gc = function() while true do end end}) return {}", "gc_campaign.lua");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("__gc finalizers are not allowed"));
  }
}

}  // namespace
}  // namespace tiltops::campaign
