// The files a campaign's runs read, each with the hash of its text: the base scenario and
// every scenario it `extends` (the whole chain), the orbit files (OPM, OEM) that chain
// names, the procedure and the libraries it `require`s (found by reading its text for
// require "name" / require("name"), recursively). They are the campaign's identity beside
// its manifest: a resume after any of them changed would mix results of two campaigns.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "campaign/campaign_file.hpp"

namespace tiltops::campaign {

// Absolute path -> FNV-1a 64 of the text (persistence::HashText). Throws std::invalid_argument
// for a file that cannot be read.
std::map<std::string, std::string> CampaignInputs(const Campaign& c);

// The first recorded input (manifest "inputs") whose file is gone or whose text no longer
// hashes to the recorded value, as "FILE changed since the campaign was prepared (hash A,
// now B)" / "FILE is gone ..."; empty when all are as recorded.
std::string ChangedInput(const nlohmann::json& recorded);

}  // namespace tiltops::campaign
