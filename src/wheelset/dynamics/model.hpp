#pragma once
// Nagurka's non-linear wheelset model (docs/model.md §5; reference equations §12.1-§12.9, labels E1-E12 in §12.18).
// Degrees of freedom: lateral displacement y, yaw psi, spin perturbation beta (absolute axle spin
// omega_2 = V/r0 + beta) and, for flexible rails, each rail's lateral displacement. Vertical displacement z and
// roll phi follow from the contact constraint z(u_L, u_R, psi), phi(u_L, u_R, psi) with u_i the wheelset
// displacement relative to rail i. In every evaluation the normal forces are solved together with the lateral
// and yaw accelerations (and the rail accelerations) from the lateral, vertical, roll and yaw equations,
// iterating because the creep forces depend on the normal forces.

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>

#include "wheelset/contact/creep_law.hpp"
#include "wheelset/dynamics/body.hpp"
#include "wheelset/dynamics/geometry_source.hpp"
#include "wheelset/dynamics/parameters.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset::dynamics {

/// Positions of the states in the state vector.
enum StateIndex : int { kY = 0, kYd, kPsi, kPsid, kBeta, kRailL, kRailLd, kRailR, kRailRd };

/// Which contacts carry the wheelset: one per wheel, or two on one wheel (tread and flange, the relative lateral
/// displacement locked at that wheel's contact jump) and one on the other.
enum class ContactMode { single, two_point_left, two_point_right };

/// Everything computed at one contact in one evaluation.
struct ContactState {
  int wheel = 0;                        ///< 0 left, 1 right
  double N = 0;                         ///< normal force [N] (negative: the constraint would pull: wheel lift)
  double xi = 0, eta = 0, spin = 0;     ///< creepages [-], [-], [1/m]
  double Fx = 0, Fy = 0, Mz = 0;        ///< creep forces on the wheel in the contact plane [N], spin moment [N m]
  double a = 0, b = 0;                  ///< contact semi-axes at this load [m]
  double lead = 0;                      ///< longitudinal position of the contact ahead of the wheel centre [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< total rail-on-wheel force in the track frame [N]
  WheelContact geometry;                ///< the contact point of the table
};

/// One evaluation of the model: the derivatives and every quantity reported as output.
struct Evaluation {
  RelativeConstraint g;
  ContactMode mode = ContactMode::single;
  int contacts = 2;              ///< active contacts
  ContactState contact[3];       ///< [0] left wheel, [1] right wheel, [2] in two-point contact the tread contact of
                                 ///< the two-point wheel (whose contact [0] or [1] is then its flange contact)
  double zd = 0, phid = 0;       ///< constraint velocities [m/s], [rad/s]
  double ydd = 0, psidd = 0, betad = 0;  ///< accelerations [m/s^2], [rad/s^2], [rad/s^2]
  double rail_acc[2] = {0, 0};   ///< rail lateral accelerations [m/s^2]
  double spin_rate = 0;          ///< absolute axle spin omega_2 [rad/s]
  double L[2] = {0, 0}, V[2] = {0, 0};  ///< lateral (outward) and vertical (downward) force of wheel on rail [N]
  double LV[2] = {0, 0};         ///< L/V per wheel [-]
  double lateral_total = 0;      ///< sum of lateral contact forces on the wheelset, track frame [N]
  double yaw_total = 0;          ///< sum of contact yaw moments about the cg, about z_T [N m]
  int iterations = 0;            ///< normal-force iterations used
  bool converged = true;
  double energy = 0;             ///< mechanical energy (kinetic + potential of gravity and of the cg load) [J]
};

/// The rails' common displacement from their design place at one instant (the track irregularities the rigid
/// constraint model takes: alignment a, lateral, and profile v, vertical; docs/model.md §5.10), with its time
/// derivatives at the forward speed (s = V t).
struct RailShift {
  double a = 0, ad = 0, add = 0;  ///< [m], [m/s], [m/s^2]
  double v = 0, vd = 0, vdd = 0;  ///< [m], [m/s], [m/s^2]
};

/// What the normal-force iteration carries from one evaluation to the next (docs/model.md §5.4): the normal
/// forces, Broyden's approximation of the inverse Jacobian of the iteration, and the rate of change of the normal
/// forces along the solution (from two evaluations): the next starting guess is N + dN_dt (t - t_N) (or N).
struct NormalForceMemory {
  double N[3] = {0, 0, 0};  ///< [N], per contact
  Eigen::Matrix3d H = -Eigen::Matrix3d::Identity();
  int contacts = 0;         ///< how many contacts N, H and dN_dt belong to (0: none, N is only a starting guess)
  double t_N = 0;           ///< the time of N [s]
  double dN_dt[3] = {0, 0, 0};  ///< [N/s]
  bool extrapolate = false;     ///< the extrapolation came nearer N than N's predecessor did
};

/// What one evaluation applies beside the state (docs/model.md §5): the forward speed, the external loads and the
/// normal-force tolerance. The model's config gives the defaults (WheelsetModel::inputs()); a solver passes its own
/// to the same model (the steady state its unknown lateral force and yaw moment, the stability sweep each speed)
/// instead of building a model per value. The vertical loads also set the normalising axle load W, which stays the
/// config's (axle_load()). No defaults of its own: start from a model's inputs().
struct Inputs {
  double speed = 0;             ///< forward speed V [m/s], > 0
  Loads loads;                  ///< external loads (lateral force and yaw moment may change per call)
  double normal_tolerance = 0;  ///< normal-force iteration converged when |dN| < tolerance * W [-], > 0
};

struct ModelConfig {
  Inertia inertia;
  ContactModel contact;
  Loads loads;
  Suspension suspension;
  Rails rails;
  Terms terms;
  double speed = 30;  ///< forward speed V [m/s], > 0
};

class WheelsetModel {
 public:
  /// Throws InputError for invalid parameters (naming the value and unit).
  WheelsetModel(ModelConfig config, std::shared_ptr<const GeometrySource> geometry, track::Track track = {});

  int state_size() const { return config_.rails.flexible ? 9 : 5; }
  const ModelConfig& config() const { return config_; }
  const GeometrySource& geometry() const { return *geometry_; }
  const track::Track& track() const { return track_; }
  /// The inputs of the config (speed, loads, normal-force tolerance): what evaluate() applies unless given others.
  const Inputs& inputs() const { return inputs_; }
  /// Static axle load W = P + m g (cg load) or P_L + P_R + m g (wheel loads) [N]: the normalising load.
  double axle_load() const;
  /// Half the lateral distance between the centred contact points, a in the normalised yaw moment [m].
  double contact_half_spacing() const { return a0_; }
  /// The hop below which a strike's opening contact is taken as landing (contact.hop_tolerance or its default) [m].
  double hop_tolerance() const { return hop_tolerance_; }

  /// Evaluates the derivatives at (t, x) in contact `mode`. `N_guess` holds the starting normal forces of the
  /// iteration (per contact) and receives the converged ones. Returns false (and e.converged = false) when the
  /// iteration fails. In a two-point mode, the wheel's contact must be at its jump and u_k' = y' - y_rk' zero.
  bool evaluate(double t, const double* x, double* dxdt, Evaluation& e, double N_guess[3],
                ContactMode mode = ContactMode::single) const;
  /// The same, carrying the iteration's memory from one evaluation to the next (fewer iterations in a time
  /// integration). `held` (single contact): the branches of the contact geometry the contacts are held on, continued
  /// smoothly beyond their jumps (HeldBranches; a time integration's steps then see no jump of the right-hand side).
  bool evaluate(double t, const double* x, double* dxdt, Evaluation& e, NormalForceMemory& memory,
                ContactMode mode = ContactMode::single, const HeldBranches* held = nullptr) const;
  /// Both with other inputs than the config's (a solver's unknown loads, another speed). `in` is checked by the
  /// caller (check_inputs): evaluate() is the inner loop.
  bool evaluate(const Inputs& in, double t, const double* x, double* dxdt, Evaluation& e, double N_guess[3],
                ContactMode mode = ContactMode::single) const;
  bool evaluate(const Inputs& in, double t, const double* x, double* dxdt, Evaluation& e,
                NormalForceMemory& memory, ContactMode mode = ContactMode::single,
                const HeldBranches* held = nullptr) const;

  /// What a contact-jump impact leads to.
  struct JumpImpact {
    /// two_point: tread and flange of the wheel carry it; tread: it stays on (or lands on) its tread; flange: its
    /// tread lifts and the flange alone carries it (the climb begins); lift: a wheel leaves every contact.
    enum class Result { two_point, tread, flange, lift } result = Result::two_point;
    int lifting_wheel = -1;          ///< lift: 0 left, 1 right
    double energy_lost = 0;          ///< kinetic energy lost [J]
    std::array<double, 3> impulse{}; ///< two-point allowed: the normal impulses of the striking wheel's tread and
                                     ///< flange and of the other wheel's tread [N s] (dynamics/impact.hpp)
    std::array<double, 3> separation{};  ///< the same contacts' normal velocities after it [m/s], > 0 opening
    double hop = 0;     ///< the ballistic hop height of a contact the impact opens [m] (lift, flange; 0 otherwise)
    bool zeno = false;  ///< the hop was below contact.hop_tolerance: resolved as the limit of landings, two-point
  };
  /// The wheelset reaches the contact jump of wheel k (0 left, 1 right), where tread and flange touch together,
  /// with a velocity that the new contact does not allow (docs/model.md §5.6). On irregular track the impact is
  /// solved in the frame that moves with the rails' common displacement (an impulse does not see its
  /// acceleration). With two-point contact allowed: the
  /// unilateral impact (dynamics::unilateral_impact, plastic or with contact.restitution) over the tread and flange
  /// of wheel k and the tread of the other wheel, in the kinetic-energy metric of Q = (y, z, phi, psi[, y_rL, y_rR]);
  /// its closed contacts give the result, a hop below contact.hop_tolerance being resolved as two-point contact (the
  /// Zeno limit, `zeno`). Plastic, the velocity after is the projection onto that contact set,
  /// Q+ = J (J^T M J)^-1 J^T M Q-. Without two-point contact: a strike rides up the flange and a descent lands on
  /// the tread (plastic projection). Modifies the velocities in x.
  JumpImpact jump_impact(int k, double t, double* x) const;
  /// The same at another contact jump y_jump of wheel k, where the contact changes without two-point contact:
  /// the result is `tread` (the side of smaller s y, s = +1 left, -1 right: away from wheel k's flange) or `flange`.
  JumpImpact jump_impact(int k, double t, double* x, double y_jump, bool two_point_allowed) const;

  /// Where wheel k's contact is on the rigid contact geometry (y of the rigid table; rigid rails: y less the
  /// alignment): the position compared with the contact jumps and climb limits (events).
  double contact_position(int k, double t, const double* x) const;
  /// The rails' common displacement at time t (zero on smooth track).
  RailShift rail_shift(double t) const;
  /// The longest step [s] from time t that resolves the rails' vertical irregularity, 0 for no limit (smooth
  /// track): the normal forces follow the rails' vertical accelerations at once and no state carries them, so the
  /// error test does not see a short dip; a step may span no more track than keeps each rail's vertical
  /// acceleration V^2 z'' within kRailAccelerationResolution of its chord between the step's ends (docs/model.md
  /// §5.10).
  double track_step(double t) const;
  /// What track_step resolves the rails' vertical acceleration to [m/s^2]: a tenth of gravity, which moves a
  /// wheel's normal force by about m/2 of it (~860 N, 2 % of the paper's static wheel load).
  static constexpr double kRailAccelerationResolution = 0.1 * gravity;

  /// Normalised lateral force sum(F_y)/(mu W) and yaw moment sum(M_z)/(mu W a) (docs/model.md §12.11).
  double normalized_lateral_force(const Evaluation& e) const;
  double normalized_yaw_moment(const Evaluation& e) const;

 private:
  /// The constraint at relative displacements u (rigid rails: u[0] = y, u[1] ignored).
  void constraint(const double u[2], double psi, RelativeConstraint& g, const HeldBranches* held = nullptr) const;
  /// Both sides of the contact jump of wheel k, u_k at the jump (rigid rails: y at the jump).
  void locked_constraint(int k, const double u[2], double psi, RelativeConstraint& tread,
                         RelativeConstraint& flange) const;
  void constraint_at_jump(int k, double y_jump, const double u[2], double psi, RelativeConstraint& inner,
                          RelativeConstraint& outer) const;
  // The stages of evaluate(), sharing what each computes in a Work (model.cpp).
  struct Work;
  bool kinematics(const double* x, Evaluation& e, Work& w) const;
  void applied_loads(Work& w) const;
  void assemble(const Evaluation& e, Work& w) const;
  bool solve_normal_forces(Evaluation& e, NormalForceMemory& memory, Work& w) const;
  void outputs(double* dxdt, Evaluation& e, Work& w) const;

  ModelConfig config_;
  Inputs inputs_;  ///< the config's
  std::shared_ptr<const GeometrySource> geometry_;
  track::Track track_;
  contact::KalkerCoefficientTable kalker_;  ///< Kalker's coefficients at the contact's Poisson's ratio
  std::unique_ptr<contact::CreepLaw> law_;
  double r0_ = 0, a0_ = 0;
  double hop_tolerance_ = 0;  ///< contact.hop_tolerance, or its default [m]
  bool irregular_ = false;    ///< the track has (common) irregularities
  GeometryLimits limits_;
};

/// Throws InputError for a non-positive speed or tolerance or a non-finite or negative load (naming value and unit).
void check_inputs(const Inputs& in);

/// Nadal's limit (tan d - mu)/(1 + mu tan d) for flange angle d [rad] and friction mu (docs/model.md §12.11).
double nadal_limit(double flange_angle, double mu);

}  // namespace wheelset::dynamics
