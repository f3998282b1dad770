// The part of a frame's service that depends on the time alone, computed ahead on a thread of
// its own (util/frame_lookahead.hpp; docs/design.md "The per-frame hot path").
//
// With the scenario's two-body ephemeris, where the satellite is, the Earth's rotation, the
// line of sight to the target and every station's look angles are functions of t: nothing
// the session does changes them. They are a third of the service monitor's work. Frames come
// at t = k·dt, so a worker can compute them for the frames to come while the session
// integrates, filters and records the present one. The worker runs the same function the
// session would run inline (ServiceMonitor::TimeGeometryAt), so a frame's numbers are the same
// bits either way; a time off the grid, or one the worker has not reached, is computed
// inline.
#pragma once

#include "util/frame_lookahead.hpp"
#include "service/service.hpp"

namespace tiltops::service {

class ServiceLookahead : public util::FrameLookahead<TimeGeometry> {
 public:
  ServiceLookahead(double dt_s, double t_first_s, Compute compute)
      : FrameLookahead(dt_s, t_first_s, std::move(compute), "tiltops-geom") {}
};

}  // namespace tiltops::service
