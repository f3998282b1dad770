// The ground's orbit knowledge apart from the truth; see control/orbit_knowledge.hpp.
#include "control/orbit_knowledge.hpp"

#include <cmath>
#include <memory>
#include <fmt/format.h>
#include <stdexcept>

#include "control/reference.hpp"
#include "control/session.hpp"
#include "sim/orbit_checks.hpp"
#include "sim/opm.hpp"
#include "sim/orbit.hpp"
#include "sim/units.hpp"

namespace tiltops::control {

sim::OrbitParams ApplyTruthOffset(const sim::OrbitParams& orbit, const sim::OrbitOffset& o) {
  sim::OrbitParams t = orbit;
  t.elements.i_rad += o.i_rad;
  t.elements.raan_rad += o.raan_rad;
  t.elements.a_m += o.a_m;
  t.elements.nu_rad += o.u_rad;
  return t;
}

sim::OrbitParams KnowledgeAtScenarioEpoch(const sim::OrbitParams& message,
                                          const sim::OrbitParams& scenario_orbit) {
  const double dt = scenario_orbit.epoch_unix_s - message.epoch_unix_s;
  if (!(std::abs(dt) <= 10.0 * 365.25 * 86400.0)) {
    throw std::invalid_argument("orbit update: epoch " + message.epoch_utc +
                                " is more than 10 years from the scenario epoch " +
                                scenario_orbit.epoch_utc);
  }
  if (!(message.elements.a_m > kEarthRadius_m)) {
    throw std::invalid_argument("orbit update: semimajor axis must exceed the Earth's radius");
  }
  sim::OrbitParams k = scenario_orbit;
  k.elements = sim::PropagateElements(message.elements, dt);
  return k;
}

void ApplyOrbitModel(ReferenceModel& reference, sim::OrbitParams knowledge,
                     const sim::OrbitParams& scenario_orbit) {
  if (scenario_orbit.model != sim::OrbitModel::kSecular) return;
  if (!std::isfinite(knowledge.slot_lon_rad)) knowledge.slot_lon_rad = scenario_orbit.slot_lon_rad;
  reference.PropagateSecular(std::make_shared<sim::SecularOrbit>(knowledge, scenario_orbit.epoch_unix_s));
}

std::string DescribeKnowledge(const sim::OrbitParams& message, const sim::OrbitParams& at_epoch,
                              const sim::OrbitParams& truth) {
  const sim::OrbitElements& e = at_epoch.elements;
  return fmt::format("orbit knowledge from {}: i = {:.4f} deg, node {:.3f} deg, a = {:.3f} km (truth: "
                     "di {:+.4f} deg, da {:+.3f} km)",
                     message.epoch_utc, deg(e.i_rad), deg(e.raan_rad), e.a_m / 1000.0,
                     deg(e.i_rad - truth.elements.i_rad), (e.a_m - truth.elements.a_m) / 1000.0);
}

std::string UpdateOrbitKnowledgeFromOpmFile(Session& session, const std::string& path,
                                            const std::string& source) {
  if (path.size() < 5 || path.compare(path.size() - 4, 4, ".opm") != 0) {
    throw std::invalid_argument("orbit update: the file must be a CCSDS OPM ending in .opm, got '" +
                                path + "'");
  }
  const sim::Opm opm = sim::LoadOpmFile(path);
  const sim::OrbitParams message = sim::OpmToOrbitParams(opm);  // checked as any orbit (sim/orbit_checks.hpp)
  // The scenario's slot holds for the knowledge too: an update that moves the satellite out of
  // it is another satellite's orbit or a typo (the route --opm checks the same).
  if (const std::string slot = sim::CheckSlot(message, session.scenario().orbit.slot_lon_rad); !slot.empty()) {
    throw std::invalid_argument("orbit update: " + path + ": " + slot);
  }
  session.UpdateOrbitKnowledge(message, source);
  return "orbit knowledge replaced from " + path + " (" + opm.object_name + ", epoch " +
         opm.epoch_text + ", " + opm.ref_frame + ")";
}

}  // namespace tiltops::control
