#pragma once
// What the rigid-constraint model (model.hpp) and the elastic-contact model (elastic_model.hpp) share about the
// wheelset as a rigid body moving along the track (docs/model.md §5.2, §5.3, §5.5): its non-spinning axes, the
// track frame's motion at the current station, and the applied loads other than the contacts.

#include <Eigen/Dense>

#include "wheelset/dynamics/parameters.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset::dynamics {

struct Inputs;
struct ModelConfig;

/// Non-spinning wheelset axes in the track frame: yaw psi about z_T, then roll phi about e1 (docs/model.md §12.2).
struct Frame {
  Eigen::Vector3d e1, e2p, e3p;
  double cps, sps, cph, sph;  ///< cos and sin of psi and phi
};
Frame frame_of(double psi, double phi);

/// The track frame at the station reached at time t (constant speed: s = V t): rolled by the design cant and the
/// cross level's roll of the rail pair (docs/model.md §5.10, §12.1).
struct TrackMotion {
  double kap = 0, cse = 1, sse = 0;  ///< curvature [1/m], cos and sin of the cant (design and cross level)
  double cant_rate = 0;              ///< d(phi_se)/dt [rad/s]
  double cant_acc = 0;               ///< d^2(phi_se)/dt^2 [rad/s^2] (the cross level's; the design ramps have none)
  double cross_level = 0;            ///< the cross level's roll alone [rad]
  double omega_Tz_rate = 0;          ///< d(omega_T,z)/dt [rad/s^2]
  Eigen::Vector3d omega_T = Eigen::Vector3d::Zero();  ///< the track frame's angular velocity [rad/s]
};
TrackMotion track_motion(const track::Track& track, double speed, double t);

/// External loads on the wheelset other than the contacts, about the cg in the track frame.
struct AppliedLoads {
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  double P_potential = 0;        ///< potential of a constant cg load, P z [J]
  double suspension_energy = 0;  ///< [J]
  /// Gravity, the track frame's centripetal acceleration and the inertial forces of its roll rate, times m [N].
  double g_lat = 0, g_vert = 0;
};
/// Throws InputError for a non-positive mass or inertia, a negative friction coefficient or invalid suspension or
/// rail parameters (what both models check; naming value and unit).
void check_body(const ModelConfig& config);

/// Loads (docs/model.md §5.5) at time t, the primary suspension and gravity at the body state (y, y', z, z'; psi',
/// phi' the frame rates relative to the track; r0 the height of the axle above the rail-top plane at z = 0).
AppliedLoads applied_loads(const Inputs& in, const Suspension& suspension, double mass, double r0, const Frame& f,
                           const TrackMotion& tm, double t, double y, double yd, double z, double zd, double psid,
                           double phid);

}  // namespace wheelset::dynamics
