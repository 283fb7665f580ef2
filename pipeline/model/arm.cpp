#include "pipeline/model/arm.h"

#include <cmath>
#include <cstring>

#include "pipeline/core/error.h"
#include "pipeline/model/coupled_wrist.h"
#include "pipeline/model/spec_to_simbody.h"

namespace msk {
namespace {

using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

SimTK::Inertia ToInertia(const std::array<double, 6>& i) { return SimTK::Inertia(i[0], i[1], i[2], i[3], i[4], i[5]); }

// Mass properties about the body origin from mass, centroid and central inertia.
SimTK::MassProperties BodyMassProperties(double m, const Vec3& com, const SimTK::Inertia& I_c) {
  return SimTK::MassProperties(m, com, I_c.shiftFromMassCenter(com, m));
}

// Hand plus peg (peg frame X_BP in the hand, centroid c_P and central inertia I_P in peg axes).
SimTK::MassProperties HandWithPeg(const BodySpec& hand, const PegSpec& peg, const Transform& X_BP) {
  const double m_h = hand.mass, m_p = peg.mass, m = m_h + m_p;
  const Vec3 c_h = ToVec3(hand.mass_center);
  const Vec3 c_p = X_BP * ToVec3(peg.mass_center);
  SimTK::Mat33 I = ToInertia(hand.inertia).shiftFromMassCenter(c_h, m_h).toMat33();
  if (m_p > 0) {
    const SimTK::Mat33 Ip = X_BP.R() * ToInertia(peg.inertia).toMat33() * ~X_BP.R();
    I += SimTK::Inertia(Ip).shiftFromMassCenter(c_p, m_p).toMat33();
  }
  const Vec3 c = (m_h * c_h + m_p * c_p) / m;
  return SimTK::MassProperties(m, c, SimTK::Inertia(I));
}

// Read access to a SimTK::Vector through its contiguous storage when it has
// one: Vector::operator[] is an out-of-line, range-checked call (Debian's
// Simbody is built without NDEBUG), ~100 of them per evaluation here.
class Values {
 public:
  explicit Values(const SimTK::Vector& v) : v_(v), p_(v.hasContiguousData() ? v.getContiguousScalarData() : nullptr) {}
  double operator[](int i) const { return p_ ? p_[i] : v_[i]; }

 private:
  const SimTK::Vector& v_;
  const double* p_;
};

}  // namespace

// ============================================================ force elements

// Muscles: z-states (a, l_m) per muscle, excitation discrete variable, tendon
// tension applied along each path (Eq. 1–5).
class Arm::MuscleElement : public SimTK::Force::Custom::Implementation {
 public:
  MuscleElement(const Arm& arm, const SimTK::GeneralForceSubsystem& forces) : arm_(arm), forces_(forces) {}

  void realizeTopology(SimTK::State& s) const override {
    const int n = arm_.num_muscles();
    SimTK::Vector z(2 * n);
    for (int i = 0; i < n; ++i) {
      z[i] = arm_.spec_.minimum_activation;
      z[n + i] = arm_.params_[i].optimal_fiber_length;
    }
    const auto sub = forces_.getMySubsystemIndex();
    z0_ = s.allocateZ(sub, z);
    // u enters only ȧ (realizeAcceleration), not the tendon forces, so an edit
    // of u invalidates only the Acceleration stage: after the controller's
    // edit the forces and the articulated-body solve stay cached (ESDIRK's
    // restart at every tick, docs/benchmarks.md §2).
    excitation_ = s.allocateDiscreteVariable(sub, SimTK::Stage::Acceleration,
                                             new SimTK::Value<SimTK::Vector>(SimTK::Vector(n, arm_.spec_.minimum_activation)));
    cache_ = s.allocateCacheEntry(sub, SimTK::Stage::Dynamics,
                                  new SimTK::Value<std::vector<MuscleDynamics>>(std::vector<MuscleDynamics>(n)));
    paths_cache_ = s.allocateCacheEntry(sub, SimTK::Stage::Position, new SimTK::Value<Paths>(Paths(n)));
  }

  // The paths depend on q only: evaluated at the Position stage, so a change
  // of q̇ alone (the speed columns of the Jacobian) or of the muscle states
  // reuses them; the buffers are reused as well (no allocation).
  void realizePosition(const SimTK::State& s) const override {
    Paths& c = SimTK::Value<Paths>::updDowncast(s.updCacheEntry(forces_.getMySubsystemIndex(), paths_cache_)).upd();
    c.X = arm_.Poses(s);
    // Once per evaluation, not once per muscle (the wrist kinematics are ~4 % of an evaluation).
    c.rates = arm_.ProximalRowRatesAt(s, c.X);
    for (int i = 0; i < arm_.num_muscles(); ++i) arm_.paths_[i].Evaluate(c.X, s.getQ(), &c.geometry[i]);
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const int n = arm_.num_muscles();
    const auto sub = forces_.getMySubsystemIndex();
    const Paths& c = SimTK::Value<Paths>::downcast(s.getCacheEntry(sub, paths_cache_)).get();
    const Values z(s.getZ(sub));
    auto& dyn = SimTK::Value<std::vector<MuscleDynamics>>::updDowncast(s.updCacheEntry(sub, cache_)).upd();
    for (int i = 0; i < n; ++i) {
      const PathGeometry& g = c.geometry[i];
      dyn[i] = EvaluateMuscle(z[z0_ + i], z[z0_ + n + i], g.length, arm_.params_[i], arm_.constants_[i]);
      if (arm_.options_.muscles) arm_.ApplyTension(c.X, c.rates, g, dyn[i].tendon_force, body_forces, mobility_forces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  void realizeAcceleration(const SimTK::State& s) const override {
    const int n = arm_.num_muscles();
    const auto sub = forces_.getMySubsystemIndex();
    const auto& dyn = SimTK::Value<std::vector<MuscleDynamics>>::downcast(s.getCacheEntry(sub, cache_)).get();
    const Values u(excitations(s)), z(s.getZ(sub));
    SimTK::Vector& zdot = s.updZDot(sub);
    double* zd = zdot.hasContiguousData() ? zdot.updContiguousScalarData() : nullptr;
    for (int i = 0; i < n; ++i) {
      const double ad = ActivationDerivative(u[i], z[z0_ + i], arm_.params_[i]);
      const double ld = dyn[i].fiber_velocity;
      if (zd) {
        zd[z0_ + i] = ad;
        zd[z0_ + n + i] = ld;
      } else {
        zdot[z0_ + i] = ad;
        zdot[z0_ + n + i] = ld;
      }
    }
  }

  const SimTK::Vector& excitations(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(s.getDiscreteVariable(forces_.getMySubsystemIndex(), excitation_)).get();
  }
  SimTK::Vector& upd_excitations(SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(s.updDiscreteVariable(forces_.getMySubsystemIndex(), excitation_)).upd();
  }
  SimTK::ZIndex z0() const { return z0_; }

 private:
  const Arm& arm_;
  const SimTK::GeneralForceSubsystem& forces_;
  mutable SimTK::ZIndex z0_;
  mutable SimTK::DiscreteVariableIndex excitation_;
  mutable SimTK::CacheEntryIndex cache_;
  struct Paths {
    explicit Paths(int n) : geometry(n) {}
    FramePoses X;
    ProximalRowRates rates;
    std::vector<PathGeometry> geometry;  // per muscle
  };
  mutable SimTK::CacheEntryIndex paths_cache_;
};

// Reserve ("virtual") actuators: one generalised torque per coordinate (docs/method.md §3).
class Arm::ReserveElement : public SimTK::Force::Custom::Implementation {
 public:
  explicit ReserveElement(const SimTK::GeneralForceSubsystem& forces) : forces_(forces) {}
  void realizeTopology(SimTK::State& s) const override {
    index_ = s.allocateDiscreteVariable(forces_.getMySubsystemIndex(), SimTK::Stage::Dynamics,
                                        new SimTK::Value<SimTK::Vector>(SimTK::Vector(kNumArmDofs, 0.0)));
  }
  void calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const SimTK::Vector& tau = torques(s);
    for (int k = 0; k < kNumArmDofs; ++k) mobility_forces[k] += tau[k];
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  const SimTK::Vector& torques(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(s.getDiscreteVariable(forces_.getMySubsystemIndex(), index_)).get();
  }
  SimTK::Vector& upd_torques(SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(s.updDiscreteVariable(forces_.getMySubsystemIndex(), index_)).upd();
  }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  mutable SimTK::DiscreteVariableIndex index_;
};

// OpenSim CoordinateLimitForce per coordinate (docs/model.md "Joint limits"):
//   τ = −K_up(q)(q − q_up) + K_low(q)(q_low − q) − c q̇,
//   K_up = K_upper·stepUp((q − q_up)/w) for q > q_up, K_low likewise below q_low.
class Arm::LimitElement : public SimTK::Force::Custom::Implementation {
 public:
  LimitElement(const std::array<CoordinateSpec, kNumArmDofs>& c, bool springs, bool damping)
      : c_(c), springs_(springs), damping_(damping) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const SimTK::Vector& q = s.getQ();
    const SimTK::Vector& u = s.getU();
    for (int k = 0; k < kNumArmDofs; ++k) {
      const CoordinateSpec& c = c_[k];
      double tau = 0;
      if (springs_) {
        const double over = (q[k] - c.upper_limit) / c.transition;
        const double under = (c.lower_limit - q[k]) / c.transition;
        const double K_up = over <= 0 ? 0.0 : c.upper_stiffness * (over >= 1 ? 1.0 : SimTK::stepUp(over));
        const double K_low = under <= 0 ? 0.0 : c.lower_stiffness * (under >= 1 ? 1.0 : SimTK::stepUp(under));
        tau += -K_up * (q[k] - c.upper_limit) + K_low * (c.lower_limit - q[k]);
      }
      if (damping_) tau -= c.damping * u[k];
      mobility_forces[k] += tau;
    }
  }
  // Elastic energy of the limit springs: ∫ K·stepUp(x/w)·x dx with x the excursion
  // beyond the limit; with σ = x/w ≤ 1 it is K w² (2σ⁵ − 5σ⁶/2 + 6σ⁷/7), beyond
  // the transition K w² (2 − 5/2 + 6/7) + K (x² − w²)/2.
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    if (!springs_) return 0;
    const SimTK::Vector& q = s.getQ();
    double e = 0;
    for (int k = 0; k < kNumArmDofs; ++k) {
      const CoordinateSpec& c = c_[k];
      e += Spring(c.upper_stiffness, q[k] - c.upper_limit, c.transition);
      e += Spring(c.lower_stiffness, c.lower_limit - q[k], c.transition);
    }
    return e;
  }

 private:
  static double Spring(double K, double x, double w) {
    if (x <= 0) return 0;
    const double sg = x / w;
    if (sg <= 1) return K * w * w * std::pow(sg, 5) * (2.0 - 2.5 * sg + 6.0 / 7.0 * sg * sg);
    return K * w * w * (2.0 - 2.5 + 6.0 / 7.0) + 0.5 * K * (x * x - w * w);
  }
  std::array<CoordinateSpec, kNumArmDofs> c_;
  bool springs_, damping_;
};

// ============================================================ Arm

Arm::Arm(ModelSpec spec, const ArmOptions& options) : spec_(std::move(spec)), options_(options) {
  for (const auto& m : spec_.muscles) {
    ThelenParameters p;
    p.name = m.name;
    p.max_isometric_force = m.max_isometric_force;
    p.optimal_fiber_length = m.optimal_fiber_length;
    p.tendon_slack_length = m.tendon_slack_length;
    p.pennation_angle_at_optimal = m.pennation_angle_at_optimal;
    p.max_contraction_velocity = m.max_contraction_velocity;
    p.activation_time_constant = spec_.activation_time_constant;
    p.deactivation_time_constant = spec_.deactivation_time_constant;
    p.minimum_activation = spec_.minimum_activation;
    p.validate(spec_.file, "/muscles/" + std::to_string(params_.size()));
    params_.push_back(p);
    constants_.emplace_back(p);
    paths_.emplace_back(m, spec_.wrap_surfaces);
  }
  wrist_ = std::make_unique<CoupledWrist>(spec_.wrist);
  X_GH_ = ToTransform(spec_.hole.in_ground);
  X_BP_ = ToTransform(spec_.peg.in_hand);

  system_ = std::make_unique<SimTK::MultibodySystem>();
  matter_ = std::make_unique<SimTK::SimbodyMatterSubsystem>(*system_);
  forces_ = std::make_unique<SimTK::GeneralForceSubsystem>(*system_);
  SimTK::SimbodyMatterSubsystem& matter = *matter_;

  // Pins: F = joint frame with z along the axis, M likewise in the child, so
  // R_PB = R_joint·Rot(axis, q).
  SimTK::MobilizedBody parent = matter.updGround();
  for (int i = 0; i < 3; ++i) {
    const PinJointSpec& pin = spec_.pins[i];
    const BodySpec& b = spec_.bodies[i];
    const Rotation R_align(SimTK::UnitVec3(ToVec3(pin.axis)), SimTK::ZAxis);
    const Transform X_PF(ToRotation(pin.parent_frame.rotation) * R_align, ToVec3(pin.parent_frame.origin));
    const Transform X_BM(R_align, Vec3(0));
    SimTK::Body::Rigid body(BodyMassProperties(b.mass, ToVec3(b.mass_center), ToInertia(b.inertia)));
    SimTK::MobilizedBody::Pin mobod(parent, X_PF, body, X_BM);
    mobod_[i] = mobod.getMobilizedBodyIndex();
    parent = mobod;
  }
  {
    SimTK::Body::Rigid hand(HandWithPeg(spec_.bodies[3], spec_.peg, X_BP_));
    wrist_mobilizer_ = new CoupledWristMobilizer(matter, *wrist_);  // owned by the mobilized body
    SimTK::MobilizedBody::Custom mobod(parent, wrist_mobilizer_,
                                       Transform(ToVec3(spec_.wrist.origin_in_radius)), hand, Transform());
    mobod_[3] = mobod.getMobilizedBodyIndex();
  }

  const Vec3 g = ToVec3(spec_.gravity);
  if (options_.gravity && g.norm() > 0)
    gravity_ = SimTK::Force::Gravity(*forces_, matter, SimTK::UnitVec3(g), g.norm()).getForceIndex();
  auto* me = new MuscleElement(*this, *forces_);
  muscle_element_ = me;
  muscles_ = SimTK::Force::Custom(*forces_, me).getForceIndex();
  auto* re = new ReserveElement(*forces_);
  reserve_element_ = re;
  reserves_ = SimTK::Force::Custom(*forces_, re).getForceIndex();
  if (options_.joint_limits || options_.joint_damping)
    limits_ = SimTK::Force::Custom(*forces_, new LimitElement(spec_.coordinates, options_.joint_limits,
                                                              options_.joint_damping)).getForceIndex();
  if (options_.contact)
    contact_ = AddPegHoleContact(*forces_, matter.getMobilizedBody(mobod_[3]), X_BP_, X_GH_, geometry(),
                                 contact_parameters());
  system_->realizeTopology();
  const SimTK::State& s = system_->getDefaultState();
  MSK_DEMAND(s.getNQ() == kNumArmDofs && s.getNU() == kNumArmDofs, "arm must have 5 q and 5 u");
  for (int i = 0; i < 3; ++i)
    MSK_DEMAND(matter.getMobilizedBody(mobod_[i]).getFirstUIndex(s) == SimTK::UIndex(i), "coordinate order");
  MSK_DEMAND(matter.getMobilizedBody(mobod_[3]).getFirstUIndex(s) == SimTK::UIndex(3), "coordinate order");
  wrist_mobilizer_->SetStateIndices(matter.getMobilizedBody(mobod_[3]).getFirstQIndex(s),
                                    matter.getMobilizedBody(mobod_[3]).getFirstUIndex(s));
}

Arm::~Arm() = default;

std::unique_ptr<Arm> Arm::Load(const std::string& model_path, const ArmOptions& options) {
  return std::make_unique<Arm>(LoadModelSpec(model_path), options);
}

std::vector<std::string> Arm::coordinate_names() const {
  return std::vector<std::string>(kArmCoordinateNames.begin(), kArmCoordinateNames.end());
}
std::vector<std::string> Arm::muscle_names() const {
  std::vector<std::string> out;
  for (const auto& m : spec_.muscles) out.push_back(m.name);
  return out;
}
Vector5d Arm::range_min() const {
  Vector5d v;
  for (int k = 0; k < 5; ++k) v[k] = spec_.coordinates[k].range_min;
  return v;
}
Vector5d Arm::range_max() const {
  Vector5d v;
  for (int k = 0; k < 5; ++k) v[k] = spec_.coordinates[k].range_max;
  return v;
}

PegHoleGeometry Arm::geometry() const {
  PegHoleGeometry g;
  g.peg_radius = spec_.peg.radius;
  g.peg_length = spec_.peg.length;
  g.hole_radius = spec_.hole.radius;
  g.hole_depth = spec_.hole.depth;
  g.top_face_radius = spec_.hole.top_outer_radius;
  return g;
}
ContactParameters Arm::contact_parameters() const {
  ContactParameters p;
  p.stiffness = spec_.contact.stiffness;
  p.dissipation = spec_.contact.dissipation;
  p.mu_static = spec_.contact.static_friction;
  p.mu_dynamic = spec_.contact.dynamic_friction;
  p.mu_viscous = spec_.contact.viscous_friction;
  p.transition_velocity = spec_.contact.transition_velocity;
  return p;
}

const SimTK::MobilizedBody& Arm::hand_body() const { return matter_->getMobilizedBody(mobod_[3]); }

SimTK::State Arm::DefaultState() const {
  SimTK::State s = system_->getDefaultState();
  Vector5d q;
  for (int k = 0; k < 5; ++k) q[k] = spec_.insertion_posture[k];
  SetQ(s, q);
  EquilibrateMuscles(s);
  system_->realize(s, SimTK::Stage::Velocity);
  return s;
}

Vector5d Arm::q(const SimTK::State& s) const {
  Vector5d v;
  for (int k = 0; k < 5; ++k) v[k] = s.getQ()[k];
  return v;
}
Vector5d Arm::qdot(const SimTK::State& s) const {
  Vector5d v;
  for (int k = 0; k < 5; ++k) v[k] = s.getU()[k];
  return v;
}
void Arm::SetQ(SimTK::State& s, const Vector5d& q) const {
  for (int k = 0; k < 5; ++k) s.updQ()[k] = q[k];
}
void Arm::SetQDot(SimTK::State& s, const Vector5d& qd) const {
  for (int k = 0; k < 5; ++k) s.updU()[k] = qd[k];
}
Eigen::VectorXd Arm::activations(const SimTK::State& s) const {
  const int n = num_muscles();
  const SimTK::Vector& z = s.getZ(forces_->getMySubsystemIndex());
  Eigen::VectorXd a(n);
  for (int i = 0; i < n; ++i) a[i] = z[muscle_element_->z0() + i];
  return a;
}
Eigen::VectorXd Arm::fiber_lengths(const SimTK::State& s) const {
  const int n = num_muscles();
  const SimTK::Vector& z = s.getZ(forces_->getMySubsystemIndex());
  Eigen::VectorXd l(n);
  for (int i = 0; i < n; ++i) l[i] = z[muscle_element_->z0() + n + i];
  return l;
}
Eigen::VectorXd Arm::excitations(const SimTK::State& s) const {
  const SimTK::Vector& u = muscle_element_->excitations(s);
  Eigen::VectorXd out(u.size());
  for (int i = 0; i < u.size(); ++i) out[i] = u[i];
  return out;
}
Vector5d Arm::reserve_torques(const SimTK::State& s) const {
  const SimTK::Vector& t = reserve_element_->torques(s);
  Vector5d out;
  for (int k = 0; k < 5; ++k) out[k] = t[k];
  return out;
}
void Arm::SetActivations(SimTK::State& s, const Eigen::VectorXd& a) const {
  MSK_DEMAND(a.size() == num_muscles(), "SetActivations: one value per muscle");
  SimTK::Vector& z = s.updZ(forces_->getMySubsystemIndex());
  for (int i = 0; i < num_muscles(); ++i) z[muscle_element_->z0() + i] = a[i];
}
void Arm::SetFiberLengths(SimTK::State& s, const Eigen::VectorXd& l) const {
  MSK_DEMAND(l.size() == num_muscles(), "SetFiberLengths: one value per muscle");
  SimTK::Vector& z = s.updZ(forces_->getMySubsystemIndex());
  for (int i = 0; i < num_muscles(); ++i) z[muscle_element_->z0() + num_muscles() + i] = l[i];
}
namespace {
// Bitwise equality of n values: an unchanged discrete variable is not touched,
// because updDiscreteVariable invalidates its stage even for equal values
// (RunTrial sets the reserves at every tick, mostly to the same zeros).
bool SameValues(const SimTK::Vector& v, const double* x, int n) {
  for (int i = 0; i < n; ++i)
    if (std::memcmp(&v[i], &x[i], sizeof(double)) != 0) return false;
  return true;
}
}  // namespace

void Arm::SetExcitations(SimTK::State& s, const Eigen::VectorXd& u) const {
  MSK_DEMAND(u.size() == num_muscles(), "SetExcitations: one value per muscle");
  if (SameValues(muscle_element_->excitations(s), u.data(), num_muscles())) return;
  SimTK::Vector& v = muscle_element_->upd_excitations(s);
  for (int i = 0; i < num_muscles(); ++i) v[i] = u[i];
}
void Arm::SetReserveTorques(SimTK::State& s, const Vector5d& tau) const {
  if (SameValues(reserve_element_->torques(s), tau.data(), kNumArmDofs)) return;
  SimTK::Vector& v = reserve_element_->upd_torques(s);
  for (int k = 0; k < 5; ++k) v[k] = tau[k];
}

int Arm::EquilibrateMuscles(SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Velocity);
  const Eigen::VectorXd l = MuscleTendonLengths(s), v = MuscleTendonSpeeds(s), a = activations(s);
  Eigen::VectorXd fiber(num_muscles());
  int failed = 0;
  for (int i = 0; i < num_muscles(); ++i) {
    const EquilibriumSolution sol = SolveEquilibriumFiberLength(a[i], l[i], v[i], params_[i]);
    if (sol.status == EquilibriumStatus::kNotConverged) ++failed;
    fiber[i] = sol.fiber_length;
  }
  SetFiberLengths(s, fiber);
  return failed;
}

// ------------------------------------------------------------ frames

FramePoses Arm::Poses(const SimTK::State& s) const {
  FramePoses X;
  X[0] = Transform();
  for (int i = 0; i < 3; ++i) X[i + 1] = matter_->getMobilizedBody(mobod_[i]).getBodyTransform(s);
  X[5] = matter_->getMobilizedBody(mobod_[3]).getBodyTransform(s);
  const SimTK::Vector& q = s.getQ();
  const auto k = wrist_->Evaluate(q[3], q[4]);
  X[4] = X[3] * Transform(k.R_FP, ToVec3(spec_.wrist.origin_in_radius));
  return X;
}

std::array<Arm::FrameVelocity, kNumModelFrames> Arm::Velocities(const SimTK::State& s) const {
  std::array<FrameVelocity, kNumModelFrames> V;
  V[0] = {Vec3(0), Vec3(0)};
  for (int i = 0; i < 3; ++i) {
    const auto& b = matter_->getMobilizedBody(mobod_[i]);
    V[i + 1] = {b.getBodyAngularVelocity(s), b.getBodyOriginVelocity(s)};
  }
  const auto& hand = matter_->getMobilizedBody(mobod_[3]);
  V[5] = {hand.getBodyAngularVelocity(s), hand.getBodyOriginVelocity(s)};
  const auto& radius = matter_->getMobilizedBody(mobod_[2]);
  const SimTK::Vector& q = s.getQ();
  const SimTK::Vector& u = s.getU();
  const auto k = wrist_->Evaluate(q[3], q[4]);
  const Rotation& R_GR = radius.getBodyRotation(s);
  V[4] = {V[3].w + R_GR * (k.w_dev * u[3] + k.w_flex * u[4]),
          radius.findStationVelocityInGround(s, ToVec3(spec_.wrist.origin_in_radius))};
  return V;
}

Arm::ProximalRowRates Arm::ProximalRowRatesAt(const SimTK::State& s, const FramePoses& X) const {
  const SimTK::Vector& q = s.getQ();
  const auto k = wrist_->Evaluate(q[3], q[4]);
  return {X[3].R() * k.w_dev, X[3].R() * k.w_flex};
}

void Arm::ApplyTension(const SimTK::State& s, const FramePoses& X, const PathGeometry& g, double T,
                       SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const {
  ProximalRowRates rates;
  for (const PathNode& n : g.nodes)
    if (n.frame == ModelFrame::kProximalRow) {
      rates = ProximalRowRatesAt(s, X);
      break;
    }
  ApplyTension(X, rates, g, T, body_forces, mobility_forces);
}

void Arm::ApplyTension(const FramePoses& X, const ProximalRowRates& rates, const PathGeometry& g, double T,
                       SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const {
  // Tension T along each straight piece loads both ends: a point force f at a point p fixed
  // in a frame adds ((p − origin) × f, f) to its body and, for the proximal row, also the
  // generalised forces of its own turn relative to the radius. Summed per body here first:
  // Simbody's Vector element access is not inlined, and a path has up to ~10 pieces (5 % of
  // an evaluation).
  std::array<SpatialVec, 4> load;
  load.fill(SpatialVec(Vec3(0), Vec3(0)));
  std::array<bool, 4> loaded{};
  double tau_dev = 0, tau_flex = 0;
  const auto add = [&](const PathNode& n, const Vec3& f_G) {
    const ModelFrame frame = n.frame;
    const Vec3& p_G = n.p_G;
    // A moving point also does work through its own motion in its frame.
    if (n.moving >= 0) mobility_forces[n.moving] += ~n.dp_dq_G * f_G;
    const int fr = static_cast<int>(frame);
    if (fr == 0) return;
    const int body = fr == 4 ? 2 : (fr == 5 ? 3 : fr - 1);
    const int simbody_frame = fr == 4 ? 3 : fr;  // proximal_row loads the radius
    load[body] += SpatialVec((p_G - X[simbody_frame].p()) % f_G, f_G);
    loaded[body] = true;
    if (frame == ModelFrame::kProximalRow) {
      const Vec3 r = p_G - X[4].p();
      tau_dev += ~(rates.w_dev % r) * f_G;
      tau_flex += ~(rates.w_flex % r) * f_G;
    }
  };
  for (size_t i = 0; i + 1 < g.nodes.size(); ++i) {
    if (!g.straight[i]) continue;
    const PathNode& a = g.nodes[i];
    const PathNode& b = g.nodes[i + 1];
    const Vec3 d = b.p_G - a.p_G;
    const double len = d.norm();
    if (len < 1e-12) continue;
    const Vec3 f = (T / len) * d;  // pulls a towards b
    add(a, f);
    add(b, -f);
  }
  for (int b = 0; b < 4; ++b)
    if (loaded[b]) body_forces[mobod_[b]] += load[b];
  if (tau_dev != 0 || tau_flex != 0) {
    mobility_forces[3] += tau_dev;
    mobility_forces[4] += tau_flex;
  }
}

double Arm::PathSpeed(const FramePoses& X, const std::array<FrameVelocity, kNumModelFrames>& V,
                      const SimTK::Vector& u, const PathGeometry& g) const {
  const auto vel = [&](const PathNode& n) {
    const int f = static_cast<int>(n.frame);
    const Vec3 v = V[f].v_origin + V[f].w % (n.p_G - X[f].p());
    return n.moving >= 0 ? v + n.dp_dq_G * u[n.moving] : v;
  };
  double speed = 0;
  for (size_t i = 0; i + 1 < g.nodes.size(); ++i) {
    if (!g.straight[i]) continue;
    const Vec3 d = g.nodes[i + 1].p_G - g.nodes[i].p_G;
    const double len = d.norm();
    if (len < 1e-12) continue;
    speed += ~(d / len) * (vel(g.nodes[i + 1]) - vel(g.nodes[i]));
  }
  return speed;
}

// ------------------------------------------------------------ muscles

Eigen::VectorXd Arm::MuscleTendonLengths(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Position);
  const FramePoses X = Poses(s);
  Eigen::VectorXd l(num_muscles());
  for (int i = 0; i < num_muscles(); ++i) l[i] = paths_[i].Evaluate(X, s.getQ()).length;
  return l;
}

Eigen::VectorXd Arm::MuscleTendonSpeeds(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Velocity);
  const FramePoses X = Poses(s);
  const auto V = Velocities(s);
  Eigen::VectorXd v(num_muscles());
  for (int i = 0; i < num_muscles(); ++i) v[i] = PathSpeed(X, V, s.getU(), paths_[i].Evaluate(X, s.getQ()));
  return v;
}

PathGeometry Arm::MusclePathGeometry(const SimTK::State& s, int muscle) const {
  system_->realize(s, SimTK::Stage::Position);
  return paths_.at(muscle).Evaluate(Poses(s), s.getQ());
}

Eigen::MatrixXd Arm::MomentArms(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Position);
  const FramePoses X = Poses(s);
  const int nb = matter_->getNumBodies();
  Eigen::MatrixXd R(num_muscles(), kNumArmDofs);
  SimTK::Vector_<SpatialVec> F(nb);
  SimTK::Vector mob(kNumArmDofs), tau;
  for (int i = 0; i < num_muscles(); ++i) {
    F.setToZero();
    mob.setToZero();
    ApplyTension(s, X, paths_[i].Evaluate(X, s.getQ()), 1.0, F, mob);
    matter_->multiplyBySystemJacobianTranspose(s, F, tau);
    for (int k = 0; k < kNumArmDofs; ++k) R(i, k) = tau[k] + mob[k];
  }
  return R;
}

Eigen::MatrixXd Arm::MomentArmsByFiniteDifference(const SimTK::State& s, double h) const {
  SimTK::State w = s;
  Eigen::MatrixXd R(num_muscles(), kNumArmDofs);
  for (int k = 0; k < kNumArmDofs; ++k) {
    const double q0 = s.getQ()[k];
    w.updQ()[k] = q0 + h;
    const Eigen::VectorXd lp = MuscleTendonLengths(w);
    w.updQ()[k] = q0 - h;
    const Eigen::VectorXd lm = MuscleTendonLengths(w);
    w.updQ()[k] = q0;
    R.col(k) = -(lp - lm) / (2 * h);
  }
  return R;
}

std::vector<MuscleDynamics> Arm::MuscleStates(const SimTK::State& s) const {
  const Eigen::VectorXd l = MuscleTendonLengths(s), a = activations(s), lm = fiber_lengths(s);
  std::vector<MuscleDynamics> out;
  for (int i = 0; i < num_muscles(); ++i) out.push_back(EvaluateMuscle(a[i], lm[i], l[i], params_[i], constants_[i]));
  return out;
}

Eigen::VectorXd Arm::TendonForces(const SimTK::State& s) const {
  const auto st = MuscleStates(s);
  Eigen::VectorXd f(num_muscles());
  for (int i = 0; i < num_muscles(); ++i) f[i] = st[i].tendon_force;
  return f;
}

// ------------------------------------------------------------ dynamics

AccelerationMap Arm::ComputeAccelerationMap(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Velocity);
  const int nb = matter_->getNumBodies();
  SimTK::Vector_<SpatialVec> body(nb);
  SimTK::Vector_<Vec3> particles(0);
  SimTK::Vector mob(kNumArmDofs);
  body.setToZero();
  mob.setToZero();
  // Every force except the actuators (muscles, reserves).
  for (int f = 0; f < forces_->getNumForces(); ++f) {
    const SimTK::ForceIndex fi(f);
    if (fi == muscles_ || fi == reserves_) continue;
    if (forces_->isForceDisabled(s, fi)) continue;
    // calcForceContribution overwrites its outputs: accumulate by hand.
    SimTK::Vector_<SpatialVec> fb;
    SimTK::Vector_<Vec3> fp;
    SimTK::Vector fm;
    forces_->getForce(fi).calcForceContribution(s, fb, fp, fm);
    body += fb;
    mob += fm;
  }
  SimTK::Vector residual, qdd0, zero_udot(kNumArmDofs, 0.0);
  matter_->calcResidualForceIgnoringConstraints(s, mob, body, zero_udot, residual);
  matter_->multiplyByMInv(s, -residual, qdd0);
  AccelerationMap map;
  for (int k = 0; k < kNumArmDofs; ++k) map.qddot0[k] = qdd0[k];
  Eigen::Matrix<double, 5, 5> Minv;
  SimTK::Vector e(kNumArmDofs), col;
  for (int k = 0; k < kNumArmDofs; ++k) {
    e.setToZero();
    e[k] = 1;
    matter_->multiplyByMInv(s, e, col);
    for (int r = 0; r < kNumArmDofs; ++r) Minv(r, k) = col[r];
  }
  const Eigen::MatrixXd R = MomentArms(s);
  map.B.resize(kNumArmDofs, num_muscles() + kNumArmDofs);
  map.B.leftCols(num_muscles()) = Minv * R.transpose();
  map.B.rightCols(kNumArmDofs) = Minv;
  return map;
}

Vector5d Arm::Accelerations(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Acceleration);
  Vector5d a;
  for (int k = 0; k < 5; ++k) a[k] = s.getUDot()[k];
  return a;
}

double Arm::MechanicalEnergy(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Dynamics);
  return system_->calcEnergy(s);
}

// ------------------------------------------------------------ peg kinematics

PegPose Arm::PegPoseInHole(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Position);
  const Transform X_HP = ~X_GH_ * hand_body().getBodyTransform(s) * X_BP_;
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) R(i, k) = X_HP.R().asMat33()(i, k);
  return PoseFromRotation(R, ToEigen(X_HP.p()));
}

Eigen::Matrix<double, 6, 5> Arm::PegPoseJacobian(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Position);
  SimTK::Matrix JF;
  matter_->calcFrameJacobian(s, mobod_[3], X_BP_.p(), JF);  // 6 × 5: rows (ω; v) in ground
  const PegPose pose = PegPoseInHole(s);
  const SimTK::Mat33 R_HG = (~X_GH_.R()).asMat33();
  // ω_H = E(θ)·θ̇ for body-fixed XYZ: columns x̂, Rx(a)ŷ, Rx(a)Ry(b)ẑ.
  const double ca = std::cos(pose.theta_x), sa = std::sin(pose.theta_x);
  const double cb = std::cos(pose.theta_y), sb = std::sin(pose.theta_y);
  Eigen::Matrix3d E;
  E << 1, 0, sb, 0, ca, -sa * cb, 0, sa, ca * cb;
  const Eigen::Matrix3d Einv = E.inverse();
  Eigen::Matrix<double, 6, 5> J;
  for (int k = 0; k < 5; ++k) {
    const Vec3 w = R_HG * Vec3(JF(0, k), JF(1, k), JF(2, k));
    const Vec3 v = R_HG * Vec3(JF(3, k), JF(4, k), JF(5, k));
    J.block<3, 1>(0, k) = ToEigen(v);
    J.block<3, 1>(3, k) = Einv * ToEigen(w);
  }
  return J;
}

Eigen::Matrix<double, 6, 1> Arm::PegVelocityInHole(const SimTK::State& s) const {
  system_->realize(s, SimTK::Stage::Velocity);
  const auto& hand = hand_body();
  const Vec3 v = ~X_GH_.R() * hand.findStationVelocityInGround(s, X_BP_.p());
  const Vec3 w = ~X_GH_.R() * hand.getBodyAngularVelocity(s);
  Eigen::Matrix<double, 6, 1> out;
  out << v[0], v[1], v[2], w[0], w[1], w[2];
  return out;
}

ContactReport Arm::Contact(const SimTK::State& s) const {
  MSK_DEMAND(contact_ != nullptr, "Arm::Contact: the arm was built without contact");
  system_->realize(s, SimTK::Stage::Velocity);
  return contact_->Evaluate(s);
}

}  // namespace msk
