// The ground's orbit knowledge, apart from the truth orbit (issue 13).
//
// The truth simulator flies the truth orbit, which never changes during a run; the ground
// computes its reference attitudes (paper Eqs. 1–8), its pivot pairs and its daily plan
// from what it believes. A scenario's `orbit` is the ground's starting knowledge and its
// `truth_orbit` offsets say how far the truth is from it; an orbit-determination product
// (an OPM) replaces the knowledge at the message's epoch. Knowledge is carried as elements at
// the scenario epoch (the ReferenceModel's time origin): a message of another epoch is moved
// there by two-body propagation, exact for the two-body orbit the reference propagates.
#pragma once

#include <string>

#include "sim/scenario.hpp"

namespace tiltops::control {

// The truth orbit: `orbit` with the scenario's truth_orbit offsets applied (Δi, ΔΩ, Δa, and
// Δu on the argument of latitude, through the true anomaly).
sim::OrbitParams ApplyTruthOffset(const sim::OrbitParams& orbit, const sim::OrbitOffset& offset);

// The message's elements moved to the scenario epoch (two-body). Throws
// std::invalid_argument if the message's orbit is not a closed GEO-class orbit the
// reference can use (a must exceed the Earth's radius) or its epoch is more than 10 years
// from the scenario's.
sim::OrbitParams KnowledgeAtScenarioEpoch(const sim::OrbitParams& message,
                                          const sim::OrbitParams& scenario_orbit);

// One line for the event log: "orbit knowledge from EPOCH: i = ..., Ω = ..., a = ...".
std::string DescribeKnowledge(const sim::OrbitParams& message, const sim::OrbitParams& at_epoch,
                              const sim::OrbitParams& truth);

class ReferenceModel;

// Issue 13: with scenario orbit.model = "secular" the reference's elements drift by the
// secular model (sim/secular_orbit.hpp) from `knowledge`, elements at its own epoch (the
// station-keeping cycle tied to the scenario epoch; a message without a slot takes the
// scenario's). With "two_body" the reference is left as it is.
void ApplyOrbitModel(ReferenceModel& reference, sim::OrbitParams knowledge,
                     const sim::OrbitParams& scenario_orbit);

class Session;

// `orbit update FILE.opm` and orbit.update(path): reads a CCSDS OPM (sim/opm.hpp; the path
// must end in .opm) and replaces the session's orbit knowledge. Returns the log line;
// throws std::invalid_argument naming the file, line and keyword of what is wrong.
std::string UpdateOrbitKnowledgeFromOpmFile(Session& session, const std::string& path,
                                            const std::string& source);

}  // namespace tiltops::control
