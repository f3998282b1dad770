// 3-2-1 attitude angles of a body frame relative to the orbit frame (docs/design.md, "Frames,
// conventions, units"): θ (pitch) about z, then φ (roll) about y, then ψ (yaw) about x, and
// the direction-cosine matrix C_bo whose rows are the body axes in orbit-frame components.
// The ground's references (control/reference.hpp) and the service geometry
// (service/service.hpp) both speak in these.
#pragma once

#include <Eigen/Dense>

namespace tiltops::sim {

struct Attitude321 {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

// The angles of the body frame given by C_bo (rows: body axes in orbit-frame components).
Attitude321 EulerFromDcm(const Eigen::Matrix3d& C_body_from_orbit);
Eigen::Matrix3d DcmFromEuler(const Attitude321& a);

}  // namespace tiltops::sim
