#include "pipeline/control/analytic_plant.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"

namespace msk {

void AnalyticPlantSpec::validate() const {
  const Eigen::Index nq = gravity_torque.size(), nm = max_force.size();
  if (nq == 0 || nm == 0) throw InputError("", "gravity_torque", "expected at least one DoF and one muscle");
  if (mass_matrix.rows() != nq || mass_matrix.cols() != nq)
    throw InputError("", "mass_matrix", "expected a square matrix of the DoF count");
  if ((mass_matrix - mass_matrix.transpose()).cwiseAbs().maxCoeff() > 1e-12 * mass_matrix.norm() ||
      mass_matrix.llt().info() != Eigen::Success)
    throw InputError("", "mass_matrix", "expected a symmetric positive definite matrix");
  if (damping.size() != nq || (damping.array() < 0).any())
    throw InputError("", "damping", "expected one damping >= 0 per DoF");
  if (moment_arms.rows() != nm || moment_arms.cols() != nq)
    throw InputError("", "moment_arms", "expected [n_muscles x n_dofs]");
  if (!(max_force.array() > 0).all()) throw InputError("", "max_force", "expected forces > 0 N");
  if (!(max_step > 0)) throw InputError("", "max_step", "expected a step > 0 s");
  activation.validate();
}

AnalyticPlantSpec ArmLikeAnalyticPlantSpec() {
  AnalyticPlantSpec s;
  const int nq = 5, nm = 16;
  // Inertias about shoulder rotation, elbow, pro/sup, deviation, flexion [kg·m²], lightly coupled.
  const Eigen::VectorXd diag = (Eigen::VectorXd(nq) << 0.060, 0.050, 0.004, 0.006, 0.006).finished();
  s.mass_matrix = diag.asDiagonal();
  for (int i = 0; i + 1 < nq; ++i) {
    const double c = 0.2 * std::sqrt(diag[i] * diag[i + 1]);
    s.mass_matrix(i, i + 1) = s.mass_matrix(i + 1, i) = c;
  }
  s.gravity_torque = (Eigen::VectorXd(nq) << 0.8, 2.5, 0.3, 0.6, 0.6).finished();
  s.damping = Eigen::VectorXd::Constant(nq, 0.05);
  // Two antagonist groups per DoF plus a few two-joint muscles (moment arms in m).
  s.moment_arms = Eigen::MatrixXd::Zero(nm, nq);
  const double arm[nq] = {0.02, 0.03, 0.01, 0.015, 0.015};
  int m = 0;
  for (int j = 0; j < nq; ++j) {
    s.moment_arms(m++, j) = arm[j];
    s.moment_arms(m++, j) = -arm[j];
  }
  s.moment_arms(10, 1) = 0.02;  s.moment_arms(10, 2) = 0.005;   // biceps-like
  s.moment_arms(11, 1) = -0.02; s.moment_arms(11, 0) = 0.01;    // triceps long head-like
  s.moment_arms(12, 3) = 0.01;  s.moment_arms(12, 4) = 0.012;   // ECR-like
  s.moment_arms(13, 3) = -0.01; s.moment_arms(13, 4) = 0.012;   // ECU-like
  s.moment_arms(14, 3) = 0.01;  s.moment_arms(14, 4) = -0.012;  // FCR-like
  s.moment_arms(15, 3) = -0.01; s.moment_arms(15, 4) = -0.012;  // FCU-like
  s.max_force = (Eigen::VectorXd(nm) << 600, 600, 800, 800, 300, 300, 250, 250, 250, 250,
                 600, 600, 300, 300, 300, 300).finished();
  return s;
}

AnalyticPlant::AnalyticPlant(AnalyticPlantSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  m_inv_ = spec_.mass_matrix.llt().solve(Eigen::MatrixXd::Identity(num_coordinates(), num_coordinates()));
  q_ = qdot_ = Eigen::VectorXd::Zero(num_coordinates());
  a_ = Eigen::VectorXd::Constant(num_muscles(), spec_.activation.minimum_activation);
  tau_ = Eigen::VectorXd::Zero(num_coordinates());
}

std::vector<std::string> AnalyticPlant::coordinate_names() const {
  std::vector<std::string> n;
  for (int i = 0; i < num_coordinates(); ++i) n.push_back("q" + std::to_string(i));
  return n;
}

std::vector<std::string> AnalyticPlant::muscle_names() const {
  std::vector<std::string> n;
  for (int i = 0; i < num_muscles(); ++i) n.push_back("m" + std::to_string(i));
  return n;
}

std::vector<ActivationDynamics> AnalyticPlant::activation_dynamics() const {
  return std::vector<ActivationDynamics>(num_muscles(), spec_.activation);
}

void AnalyticPlant::Reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                          const Eigen::VectorXd& activation, const Eigen::VectorXd& reserve_torque) {
  MSK_DEMAND(q.size() == num_coordinates() && qdot.size() == num_coordinates() &&
                 activation.size() == num_muscles(),
             "Reset: wrong sizes");
  t_ = t;
  q_ = q;
  qdot_ = qdot;
  a_ = activation.cwiseMax(spec_.activation.minimum_activation).cwiseMin(1.0);
  tau_ = reserve_torque.size() ? reserve_torque : Eigen::VectorXd::Zero(num_coordinates());
}

Eigen::VectorXd AnalyticPlant::GravityTorque(const Eigen::VectorXd& q) const {
  return -spec_.gravity_torque.cwiseProduct(q.array().sin().matrix());
}

Eigen::VectorXd AnalyticPlant::Acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                            const Eigen::VectorXd& a, const Eigen::VectorXd& tau) const {
  return m_inv_ * (GravityTorque(q) - spec_.damping.cwiseProduct(qdot) +
                   spec_.moment_arms.transpose() * spec_.max_force.cwiseProduct(a) + tau);
}

PlantLinearization AnalyticPlant::Linearize() const {
  PlantLinearization l;
  l.qddot_passive = m_inv_ * (GravityTorque(q_) - spec_.damping.cwiseProduct(qdot_));
  l.qddot_per_force = m_inv_ * spec_.moment_arms.transpose();
  l.qddot_per_reserve = m_inv_;
  l.force_offset = Eigen::VectorXd::Zero(num_muscles());
  l.force_slope = spec_.max_force;
  return l;
}

PlantLinearization AnalyticPlant::LinearizeAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const {
  PlantLinearization l;
  l.qddot_passive = m_inv_ * (GravityTorque(q) - spec_.damping.cwiseProduct(qdot));
  l.qddot_per_force = m_inv_ * spec_.moment_arms.transpose();
  l.qddot_per_reserve = m_inv_;
  return l;
}

Eigen::VectorXd AnalyticPlant::PredictTendonForces(const Eigen::VectorXd& u, double horizon,
                                                   const Eigen::VectorXd&, const Eigen::VectorXd&) const {
  MSK_DEMAND(u.size() == num_muscles(), "PredictTendonForces: one excitation per muscle");
  Eigen::VectorXd f(num_muscles());
  for (int i = 0; i < num_muscles(); ++i)
    f[i] = spec_.max_force[i] * ActivationAfterWindow(u[i], a_[i], horizon, spec_.activation).activation;
  return f;
}

void AnalyticPlant::Advance(const Eigen::VectorXd& u, const Eigen::VectorXd& tau, double duration) {
  MSK_DEMAND(u.size() == num_muscles() && tau.size() == num_coordinates() && duration > 0,
             "Advance: wrong sizes or duration");
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / spec_.max_step - 1e-9)));
  const double h = duration / steps;
  const Eigen::VectorXd a0 = a_;
  auto act = [&](double s) {  // exact a(t₀ + s) for u held (activation_window.h)
    Eigen::VectorXd a(num_muscles());
    for (int i = 0; i < num_muscles(); ++i)
      a[i] = ActivationAfterWindow(u[i], a0[i], s, spec_.activation).activation;
    return a;
  };
  Eigen::VectorXd q = q_, v = qdot_;
  for (int k = 0; k < steps; ++k) {
    const double s = k * h;
    const Eigen::VectorXd a_lo = act(s), a_mid = act(s + 0.5 * h), a_hi = act(s + h);
    const Eigen::VectorXd k1q = v, k1v = Acceleration(q, v, a_lo, tau);
    const Eigen::VectorXd k2q = v + 0.5 * h * k1v, k2v = Acceleration(q + 0.5 * h * k1q, k2q, a_mid, tau);
    const Eigen::VectorXd k3q = v + 0.5 * h * k2v, k3v = Acceleration(q + 0.5 * h * k2q, k3q, a_mid, tau);
    const Eigen::VectorXd k4q = v + h * k3v, k4v = Acceleration(q + h * k3q, k4q, a_hi, tau);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  if (!q.allFinite() || !v.allFinite()) throw NumericalError("analytic plant: integration blew up");
  q_ = q;
  qdot_ = v;
  a_ = act(duration);
  tau_ = tau;
  t_ += duration;
}

}  // namespace msk
