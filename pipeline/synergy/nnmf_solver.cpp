#include "pipeline/synergy/nnmf_solver.h"

#include "pipeline/synergy/nnmf_h_pass.h"
#include "pipeline/synergy/random.h"
#include "pipeline/synergy/sparseness.h"
#include "pipeline/synergy/vaf.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace msk {
namespace nnmf_detail {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Below this fraction of ‖A‖²_F the Gram form of f (a difference of terms of
// size ‖A‖²_F) has lost too many digits; f is then computed directly.
constexpr double kDirectObjectiveBelow = 1e-6;
// f ≤ kExactFit·‖A‖²_F is an exact fit (VAF = 1 to 13 digits).
constexpr double kExactFit = 1e-13;
// The sparse W line search gives up when η falls below this multiple of η₀.
constexpr double kMinStepRatio = 1e-14;
// HALS sweeps of the pass that computes the starting H from the starting W.
constexpr int kStartSweeps = 8;
// Coarse start (see Run::CoarseStart): every 8th column, used when that gives
// at least max(1000, 50 l) columns.
constexpr Eigen::Index kCoarseStride = 8;
constexpr Eigen::Index kCoarseMinColumns = 1000;
// Extrapolation of the unconstrained solver: the adaptive scheme of Ang &
// Gillis (2019, Neural Computation 31(2)), factors chosen here on the planted
// benchmark problems; iteration counts moved by at most ±2 over
// β₀ ∈ [0.3, 0.9], γ ∈ [1.05, 1.3], η ∈ [1.5, 2] (16×10⁴, rank 4, random start).
constexpr double kBetaInitial = 0.5;
constexpr double kBetaGrow = 1.1;      // γ: β ← min(β̄, γβ) after a success
constexpr double kBetaCapGrow = 1.05;  // γ̄: β̄ ← min(1, γ̄β̄) after a success
constexpr double kBetaShrink = 1.5;    // η: β̄ ← β, β ← β/η after a failure
// Gram start (see Run::GramStart): used while at most this fraction of the
// columns has an entry of its least-squares h_j = G⁻¹Wᵀa_j below 0; at most
// kGramRounds re-partitions; the inner iterations (each costing |K| columns,
// not n) stop at a relative decrease of kGramTolerance over kGramWindow
// iterations, or after kGramMaxInner, or once they have cost kGramPassBudget
// passes over A.
// (Set on the collinear matrices of bench/synergy_family.py: 5000 inner
// iterations per round instead of 1000 cost 2x the time for a relative
// objective change below 1e-7; the tolerance hardly ever binds first.)
constexpr double kGramMaxConstrained = 0.05;
constexpr int kGramRounds = 4;
constexpr double kGramTolerance = 1e-9;
constexpr int kGramWindow = 10;
constexpr int kGramMaxInner = 1000;
constexpr double kGramPassBudget = 20.0;

// f(W, H) = ‖A‖² − 2⟨W, AHᵀ⟩ + ⟨WᵀW, HHᵀ⟩: O(m l²) instead of O(m l n).
double GramObjective(double a2, const MatrixXd& W, const Stats& s) {
  const MatrixXd G = W.transpose() * W;
  return a2 - 2.0 * W.cwiseProduct(s.AHt).sum() + G.cwiseProduct(s.HHt).sum();
}

// HALS on the columns of W given the statistics of H (exact coordinate
// minimisation of each column, Gauss–Seidel over k):
//   W_k ← max(0, W_k + ((AHᵀ)_k − W (HHᵀ)_k)/(HHᵀ)_kk).
void HalsW(const Stats& s, int sweeps, MatrixXd* W) {
  const Index l = W->cols();
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (Index k = 0; k < l; ++k) {
      const double hkk = s.HHt(k, k);
      if (!(hkk > 0.0)) continue;  // zero row of H: W_k does not matter
      W->col(k) = (W->col(k) + (s.AHt.col(k) - (*W) * s.HHt.col(k)) / hkk).cwiseMax(0.0);
    }
  }
}

// Lee & Seung: W ← W ⊙ (AHᵀ) ⊘ (W HHᵀ).
void MultiplicativeW(const Stats& s, MatrixXd* W) {
  const MatrixXd denominator = (*W) * s.HHt;
  for (Index k = 0; k < W->cols(); ++k) {
    for (Index i = 0; i < W->rows(); ++i) {
      if (denominator(i, k) > 0.0) (*W)(i, k) *= s.AHt(i, k) / denominator(i, k);
    }
  }
}

// Rescales row k of H_true by factor[k] (through the pending scale) and the
// statistics with it; W's columns take the inverse so WH is unchanged.
// Non-positive or non-finite factors (zero rows/columns) are skipped.
VectorXd RescaleRows(const VectorXd& factor, MatrixXd* W, VectorXd* scale, Stats* s) {
  VectorXd applied = VectorXd::Ones(W->cols());
  for (Index k = 0; k < W->cols(); ++k) {
    const double f = factor[k];
    if (!(f > 0.0) || !std::isfinite(f)) continue;
    applied[k] = f;
    (*scale)[k] *= f;
    W->col(k) /= f;
    s->AHt.col(k) *= f;
    s->HHt.row(k) *= f;
    s->HHt.col(k) *= f;
  }
  return applied;
}

// NNDSVDa start (Boutsidis & Gallopoulos 2008, with zeros filled by the mean
// of A as in scikit-learn's "nndsvda"): from the l leading singular triplets
// (σ_k, u_k, v_k) of A, W_k = sqrt(σ_k s_k)·p_k and H_k = sqrt(σ_k s_k)·q_k,
// where (p_k, q_k) is the unit-normalised positive or negative part of
// (u_k, v_k), whichever has the larger product of norms s_k (the first
// triplet is taken in absolute value). The singular vectors come from the
// eigen-decomposition of the m×m matrix AAᵀ (m is small), v_k = Aᵀu_k/σ_k.
void NndsvdaStart(const MatrixXd& A, MatrixXd* W, MatrixXd* Ht) {
  const Index m = A.rows(), l = W->cols();
  MatrixXd C = MatrixXd::Zero(m, m);
  C.selfadjointView<Eigen::Lower>().rankUpdate(A);
  const MatrixXd full = C.selfadjointView<Eigen::Lower>();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(full);
  // Leading l eigenvectors (the solver sorts eigenvalues in increasing order).
  MatrixXd U(m, l);
  VectorXd sigma(l);
  for (Index k = 0; k < l; ++k) {
    U.col(k) = eig.eigenvectors().col(m - 1 - k);
    sigma[k] = std::sqrt(std::max(eig.eigenvalues()[m - 1 - k], 0.0));
  }
  MatrixXd V = A.transpose() * U;  // n×l, column k = σ_k v_k
  for (Index k = 0; k < l; ++k) {
    if (sigma[k] > 0.0) V.col(k) /= sigma[k];
  }
  for (Index k = 0; k < l; ++k) {
    const VectorXd u = U.col(k), v = V.col(k);
    if (k == 0) {
      W->col(k) = std::sqrt(sigma[k]) * u.cwiseAbs();
      Ht->col(k) = std::sqrt(sigma[k]) * v.cwiseAbs();
      continue;
    }
    const VectorXd up = u.cwiseMax(0.0), un = (-u).cwiseMax(0.0);
    const VectorXd vp = v.cwiseMax(0.0), vn = (-v).cwiseMax(0.0);
    const double mp = up.norm() * vp.norm(), mn = un.norm() * vn.norm();
    const bool positive = mp > mn;
    const VectorXd& p = positive ? up : un;
    const VectorXd& q = positive ? vp : vn;
    const double lambda = std::sqrt(sigma[k] * (positive ? mp : mn));
    const double pn = p.norm(), qn = q.norm();
    W->col(k) = pn > 0.0 ? VectorXd(lambda * p / pn) : VectorXd::Zero(m);
    Ht->col(k) = qn > 0.0 ? VectorXd(lambda * q / qn) : VectorXd::Zero(Ht->rows());
  }
  // Zeros would stay zero under the multiplicative rule and slow HALS down:
  // fill them with the mean of A ("nndsvda").
  const double fill = A.mean();
  const double eps = 1e-12 * std::max(W->maxCoeff(), Ht->maxCoeff());
  *W = (W->array() <= eps).select(fill, W->array());
  *Ht = (Ht->array() <= eps).select(fill, Ht->array());
}

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c);
  return buffer;
}

// The state of one restart and its two algorithms.
class Run {
 public:
  Run(const MatrixXd& A, double a2, const NnmfOptions& o, uint64_t seed, bool svd_start)
      : A_(A), a2_(a2), o_(o), m_(A.rows()), n_(A.cols()), l_(o.rank),
        sparse_(o.sparseness_w.has_value()), target_(sparse_ ? *o.sparseness_w : 0.0) {
    const bool hals_h = sparse_ ? o.h_update == NnmfHUpdate::kHals
                                : o.unconstrained_solver == NnmfUnconstrainedSolver::kHals;
    kernel_ = hals_h ? HKernel::kHals : HKernel::kMultiplicative;
    h_sweeps_ = hals_h ? o.hals_h_sweeps : 1;
    Start(seed, svd_start);
  }

  RunOutput Solve() {
    if (sparse_) {
      SolveSparse();
    } else {
      SolveUnconstrained();
    }
    return Finish();
  }

 private:
  // f of (Wc, H_true = Hts·diag(sc)) whose statistics are s.
  double Objective(const MatrixXd& Wc, const Stats& s, const MatrixXd& Hts, const VectorXd& sc) const {
    const double f = GramObjective(a2_, Wc, s);
    if (f < kDirectObjectiveBelow * a2_) {
      return ResidualSquaredNorm(A_, Wc * sc.asDiagonal(), Hts.transpose());
    }
    return f;
  }

  // W from U(0, 1] (or NNDSVDa), unit columns, projected to the target
  // sparseness. H: for the HALS kernel, one HALS pass from the NNDSVDa H or
  // from H = 0 (coordinate descent needs no positive start, and its output
  // statistics give f₀ without another pass over A); for the multiplicative
  // kernel (which can never leave a zero) U(0, 1] or NNDSVDa, scaled by the
  // best multiple α = ⟨A, WH⟩/‖WH‖².
  void Start(uint64_t seed, bool svd_start) {
    W_.resize(m_, l_);
    Ht_.resize(n_, l_);
    Rng rng(seed);
    const bool coarse = CoarseStart(seed, svd_start);
    if (coarse) {
      // W from the coarse problem; H from it below (HALS from H = 0).
    } else if (svd_start) {
      NndsvdaStart(A_, &W_, &Ht_);
    } else {
      for (Index k = 0; k < l_; ++k)
        for (Index i = 0; i < m_; ++i) W_(i, k) = 1.0 - rng.Uniform();
    }
    for (Index k = 0; k < l_; ++k) {
      W_.col(k).normalize();
      if (sparse_) W_.col(k) = ProjectToSparseness(W_.col(k), target_);
    }
    scale_ = VectorXd::Ones(l_);
    ones_ = VectorXd::Ones(l_);
    const bool gram = GramStart();
    if (kernel_ == HKernel::kHals) {
      if (!gram && (coarse || !svd_start)) Ht_.setZero();
      HPass(A_, W_, scale_, Ht_, Extrapolation{}, HKernel::kHals, kStartSweeps, &Htbuf_, &st_);
      Ht_.swap(Htbuf_);
    } else {
      if (!svd_start) {
        for (Index j = 0; j < n_; ++j)
          for (Index k = 0; k < l_; ++k) Ht_(j, k) = 1.0 - rng.Uniform();
      }
      st_ = Stats{A_ * Ht_, Ht_.transpose() * Ht_};
      const double num = W_.cwiseProduct(st_.AHt).sum();
      const double den = (W_.transpose() * W_).cwiseProduct(st_.HHt).sum();
      if (num > 0.0 && den > 0.0) {
        const double alpha = num / den;
        Ht_ *= alpha;
        st_.AHt *= alpha;
        st_.HHt *= alpha * alpha;
      }
    }
    f_ = Objective(W_, st_, Ht_, scale_);
    out_.initial_objective = f_;
    f_all_.assign(1, f_);
  }

  // Coarse start of the unconstrained HALS solver for many columns: solve the
  // same problem on every kCoarseStride-th column (recursively, with the same
  // options and seed) and start from its W. W is m×l and overdetermined by
  // far fewer than n columns, so most of the early iterations run at a
  // fraction of the cost; the full problem then only refines. Returns whether
  // W_ was set.
  bool CoarseStart(uint64_t seed, bool svd_start) {
    if (sparse_ || kernel_ != HKernel::kHals || !o_.coarse_start) return false;
    if (n_ / kCoarseStride < std::max<Index>(kCoarseMinColumns, 50 * l_)) return false;
    const Index nc = (n_ + kCoarseStride - 1) / kCoarseStride;
    MatrixXd Ac(m_, nc);
    for (Index j = 0; j < nc; ++j) Ac.col(j) = A_.col(j * kCoarseStride);
    const double a2c = Ac.squaredNorm();
    if (!(a2c > 0.0)) return false;
    NnmfOptions oc = o_;
    oc.record_history = false;
    RunOutput c = Run(Ac, a2c, oc, seed, svd_start).Solve();
    W_ = c.W;
    out_.coarse_iterations = c.iterations + c.coarse_iterations;
    out_.gram_iterations += c.gram_iterations;
    out_.gram_passes += c.gram_passes / static_cast<double>(kCoarseStride);
    out_.coarse_columns = nc;
    return true;
  }

  // G⁻¹ of a Gram matrix G = WᵀW by Cholesky; false when G is not safely positive
  // definite (rcond ≤ 1e-12).
  bool InverseGram(const MatrixXd& G, MatrixXd* inverse) const {
    const Eigen::LLT<MatrixXd> llt(G);
    if (llt.info() != Eigen::Success || !(llt.rcond() > 1e-12)) return false;
    *inverse = llt.solve(MatrixXd::Identity(l_, l_));
    return true;
  }

  // Gram start of the unconstrained HALS solver (docs/synergies.md §3.2).
  // With m ≪ n, a column j whose least-squares coefficients u_j = G⁻¹Wᵀa_j
  // (G = WᵀW) are all ≥ 0 has them as its exact H column, and the columns of
  // such a set F enter every statistic only through C_F = Σ_{j∈F} a_j a_jᵀ
  // (m×m): A_F H_Fᵀ = C_F W G⁻¹, H_F H_Fᵀ = G⁻¹WᵀC_F W G⁻¹ and
  // ‖A_F − W H_F‖² = tr C_F − tr(G⁻¹WᵀC_F W). So, with F fixed and only the
  // other columns K held explicitly (HALS on them), one alternating iteration
  // costs O(m²l + |K|ml) instead of O(nml). One pass over A finds K for the
  // current W; the relaxed problem (H_F free) is solved on (C_F, A_K) by
  // exact H_F + HALS on H_K and W; a new pass checks that no column of F got a
  // negative coefficient (then the relaxed optimum is feasible: H = max(0, U)
  // is exact on F) or re-partitions. Used only while |K| ≤ 5 % of n
  // (all-positive, collinear data, where plain HALS crawls along a flat
  // valley for hundreds of passes); otherwise it stops after the first pass
  // and the start is unchanged. Sets W_ (and Ht_ to max(0, U)) and returns
  // whether it did; the solver proper then runs from there to the usual
  // criterion, so the result is a converged HALS result as without it.
  bool GramStart() {
    if (sparse_ || kernel_ != HKernel::kHals || !o_.gram_start) return false;
    MatrixXd W = W_, U(n_, l_), C, Ak;
    std::vector<Index> constrained, previous;
    double passes = 0.0;
    bool changed = false;
    for (int round = 0;; ++round) {
      MatrixXd Ginv;
      if (!InverseGram(W.transpose() * W, &Ginv)) break;
      // One pass: U = AᵀW G⁻¹ and the columns with a negative entry.
      constexpr Index kBlock = 256;
      // The first pass stops as soon as too many columns are constrained (the usual
      // case for data with zeros: then it costs a fraction of a pass and the start
      // is unchanged). Later passes run to the end: U must describe W_ on return.
      constrained.clear();
      const size_t limit = round == 0 ? static_cast<size_t>(kGramMaxConstrained * static_cast<double>(n_))
                                      : static_cast<size_t>(n_);
      Index seen = 0;
      for (Index j0 = 0; j0 < n_ && constrained.size() <= limit; j0 += kBlock) {
        const Index b = std::min(kBlock, n_ - j0);
        auto Ub = U.middleRows(j0, b);
        Ub.noalias() = A_.middleCols(j0, b).transpose() * W;
        Ub = Ub * Ginv;
        for (Index j = 0; j < b; ++j)
          if (Ub.row(j).minCoeff() < 0.0) constrained.push_back(j0 + j);
        seen += b;
      }
      passes += static_cast<double>(seen) / static_cast<double>(n_);
      if (seen < n_) break;  // round 0 only: too many constraints, start unchanged
      if (round > 0) {
        W_ = W;  // the relaxed optimum of the previous round
        changed = true;
        // Feasible: no column of F turned negative (K only shrank).
        if (std::includes(previous.begin(), previous.end(), constrained.begin(), constrained.end())) break;
      }
      if (round == kGramRounds) break;
      if (static_cast<double>(constrained.size()) > kGramMaxConstrained * static_cast<double>(n_)) break;
      if (C.size() == 0) {
        C = MatrixXd::Zero(m_, m_);
        for (Index j0 = 0; j0 < n_; j0 += kBlock) {
          const Index b = std::min(kBlock, n_ - j0);
          C.noalias() += A_.middleCols(j0, b) * A_.middleCols(j0, b).transpose();
        }
        passes += 1.0;
      }
      const Index k = static_cast<Index>(constrained.size());
      Ak.resize(m_, k);
      MatrixXd HtK(k, l_), HtKbuf;
      for (Index c = 0; c < k; ++c) {
        Ak.col(c) = A_.col(constrained[c]);
        HtK.row(c) = U.row(constrained[c]).cwiseMax(0.0);
      }
      const MatrixXd CF = C - Ak * Ak.transpose();
      const double trCF = CF.trace(), ak2 = Ak.squaredNorm();
      const VectorXd unit = VectorXd::Ones(l_);
      const int max_inner = static_cast<int>(std::min<double>(
          kGramMaxInner, std::max(50.0, kGramPassBudget * static_cast<double>(n_) / std::max<double>(1.0, k))));
      std::vector<double> history;
      Stats sk;
      for (int it = 0; it < max_inner; ++it) {
        const MatrixXd Gi = W.transpose() * W;
        MatrixXd Gin;
        if (!InverseGram(Gi, &Gin)) break;
        const MatrixXd P = CF * W;                 // C_F W
        const MatrixXd WtP = W.transpose() * P;    // WᵀC_F W
        HPass(Ak, W, unit, HtK, Extrapolation{}, HKernel::kHals, h_sweeps_, &HtKbuf, &sk);
        HtK.swap(HtKbuf);
        const double fk = ak2 - 2.0 * W.cwiseProduct(sk.AHt).sum() + Gi.cwiseProduct(sk.HHt).sum();
        const double ff = trCF - Gin.cwiseProduct(WtP).sum();  // tr(G⁻¹WᵀC_F W), both symmetric
        history.push_back(fk + ff);
        const size_t h = history.size();
        if (h > static_cast<size_t>(kGramWindow) &&
            history[h - 1 - kGramWindow] - history[h - 1] <= kGramTolerance * history[h - 1 - kGramWindow])
          break;
        Stats s{sk.AHt + P * Gin, sk.HHt + Gin * WtP * Gin};
        HalsW(s, o_.hals_w_sweeps, &W);
        // Unit columns of W, rows of H_K inversely (H_F follows W by itself).
        for (Index c = 0; c < l_; ++c) {
          const double norm = W.col(c).norm();
          if (norm > 0.0) {
            W.col(c) /= norm;
            HtK.col(c) *= norm;
          }
        }
        passes += static_cast<double>(k) / static_cast<double>(n_);
      }
      out_.gram_iterations += static_cast<int>(history.size());
      previous = constrained;
    }
    out_.gram_passes += passes;
    if (!changed) return false;
    Ht_ = U.cwiseMax(0.0);
    return true;
  }

  // Convergence test after iteration k = it_ (sets status and message).
  bool Converged() {
    const int k = it_;
    if (f_ <= kExactFit * a2_) {
      out_.outcome = Outcome::Converged(Format("exact fit: f = %.3g <= 1e-13 ||A||^2 after %.0f iterations", f_, k));
      return true;
    }
    if (k >= o_.window) {
      const double f_old = f_all_[k - o_.window];
      const double decrease = f_old - f_;
      if (decrease <= o_.tolerance * f_old) {
        out_.outcome = Outcome::Converged(Format("relative decrease of f over the window %.3g <= tolerance %.3g "
                              "after %.0f iterations",
                              decrease / f_old, o_.tolerance, k));
        return true;
      }
    }
    return false;
  }

  // Hoyer (2004): H update (Eq. 25 or HALS) accepted if f does not increase;
  // rows of H to unit norm; projected gradient step on W with the adaptive step.
  void SolveSparse() {
    MatrixXd Wn(m_, l_);
    double eta = 0.0, eta0 = 0.0;
    bool done = false;
    while (!done && it_ < o_.max_iterations) {
      ++it_;
      HPass(A_, W_, scale_, Ht_, Extrapolation{}, kernel_, h_sweeps_, &Htbuf_, &cand_);
      const double fh = Objective(W_, cand_, Htbuf_, ones_);
      if (fh <= f_) {
        Ht_.swap(Htbuf_);
        scale_.setOnes();
        std::swap(st_, cand_);
        f_ = fh;
      } else {
        ++out_.rejected_updates;
      }
      // Unit-norm rows of H: ∇_W f then has Lipschitz constant λ_max(HHᵀ) ∈ [1, l]
      // whatever the scale of A, so η₀ = 1/λ_max needs no tuning to the data.
      RescaleRows(st_.HHt.diagonal().cwiseSqrt().cwiseInverse(), &W_, &scale_, &st_);
      const MatrixXd grad = W_ * st_.HHt - st_.AHt;  // ½∇_W f = (WH − A)Hᵀ (Eq. 22)
      if (eta0 == 0.0) {
        const double lmax = Eigen::SelfAdjointEigenSolver<MatrixXd>(st_.HHt, Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .maxCoeff();
        eta0 = lmax > 0.0 ? 1.0 / lmax : 1.0;
        eta = eta0;
      }
      bool accepted = false;
      double fw = f_;
      while (eta >= kMinStepRatio * eta0) {
        Wn = W_ - eta * grad;
        for (Index k = 0; k < l_; ++k) Wn.col(k) = ProjectToSparseness(Wn.col(k), target_);
        fw = Objective(Wn, st_, Ht_, scale_);
        if (fw <= f_) {
          accepted = true;
          break;
        }
        eta *= 0.5;
      }
      if (accepted) {
        W_.swap(Wn);
        f_ = fw;
        eta *= 1.2;
      } else {
        out_.outcome = Outcome::Converged(Format("no descent step for W down to step %.3g (%.0e of the initial "
                              "step) after %.0f iterations: stationary point",
                              eta, kMinStepRatio, it_));
        done = true;
      }
      f_all_.push_back(f_);
      if (!done) done = Converged();
    }
    if (!done) NoConvergence();
  }

  // One iteration = W update (HALS sweeps or multiplicative) from the
  // statistics of H, then one pass over A updating H with the extrapolated
  // W_y = max(0, W_n + β(W_n − W_n,prev)) from the extrapolated start
  // max(0, H + β(H − H_prev)); the pair (W_y, H_new) is accepted only if f
  // does not increase. Extrapolating W costs nothing (m×l); β adapts as in
  // Ang & Gillis (2019): after a success β ← min(β̄, γβ), β̄ ← min(1, γ̄β̄);
  // after a failure β̄ ← β, β ← β/η and the next iteration is a plain one
  // (plain HALS cannot increase f in exact arithmetic).
  void SolveUnconstrained() {
    MatrixXd Wn(m_, l_), Wy(m_, l_), Wn_prev(m_, l_), Ht_prev;
    VectorXd prev_scale = scale_;
    bool have_prev = false;
    // Not for the multiplicative rule: clipping the extrapolated point at 0
    // creates exact zeros, which multiplicative updates can never leave.
    const bool extrapolate = o_.extrapolate && kernel_ == HKernel::kHals;
    double beta = extrapolate ? kBetaInitial : 0.0, beta_cap = 1.0;
    bool done = false;
    while (!done && it_ < o_.max_iterations) {
      ++it_;
      Wn = W_;
      if (kernel_ == HKernel::kHals) {
        HalsW(st_, o_.hals_w_sweeps, &Wn);
      } else {
        MultiplicativeW(st_, &Wn);
      }
      const bool extrapolated = have_prev && beta > 0.0;
      Extrapolation ex;
      if (extrapolated) {
        Wy = (Wn + beta * (Wn - Wn_prev)).cwiseMax(0.0);
        ex = Extrapolation{beta, &Ht_prev, &prev_scale};
      } else {
        Wy = Wn;
      }
      HPass(A_, Wy, scale_, Ht_, ex, kernel_, h_sweeps_, &Htbuf_, &cand_);
      const double fn = Objective(Wy, cand_, Htbuf_, ones_);
      if (fn <= f_) {
        // Rotate the H buffers: previous ← current ← new (the old previous
        // buffer becomes the next output).
        if (extrapolate) {
          Ht_prev.swap(Ht_);
          prev_scale = scale_;
          Ht_.swap(Htbuf_);
        } else {
          Ht_.swap(Htbuf_);
        }
        W_ = Wy;
        Wn_prev = Wn;
        scale_.setOnes();
        std::swap(st_, cand_);
        f_ = fn;
        // Unit-norm columns of W (H rows inversely): keeps WᵀW well scaled;
        // W_n,prev is expressed in the same scaling for the next extrapolation.
        const VectorXd applied = RescaleRows(W_.colwise().norm().transpose(), &W_, &scale_, &st_);
        Wn_prev = Wn_prev * applied.cwiseInverse().asDiagonal();
        have_prev = true;
        if (extrapolated) {
          beta_cap = std::min(1.0, kBetaCapGrow * beta_cap);
          beta = std::min(beta_cap, kBetaGrow * beta);
        }
      } else if (extrapolated) {
        ++out_.rejected_extrapolations;
        beta_cap = beta;
        beta /= kBetaShrink;
        have_prev = false;
      } else {
        ++out_.rejected_updates;
      }
      f_all_.push_back(f_);
      done = Converged();
    }
    if (!done) NoConvergence();
  }

  void NoConvergence() {
    const int k = it_;
    const double rel = k >= o_.window ? (f_all_[k - o_.window] - f_) / f_all_[k - o_.window] : 1.0;
    out_.outcome = Outcome::NotConverged(Format("max_iterations = %.0f reached; last relative decrease over the window "
                          "%.3g (tolerance %.3g)",
                          o_.max_iterations, rel, o_.tolerance));
  }

  // H_true, W with unit-norm columns (a zero column stays zero), and the
  // objective computed directly (not from the Gram form).
  RunOutput Finish() {
    MatrixXd H = scale_.asDiagonal() * Ht_.transpose();
    for (Index k = 0; k < l_; ++k) {
      const double norm = W_.col(k).norm();
      if (norm > 0.0) {
        W_.col(k) /= norm;
        H.row(k) *= norm;
      }
    }
    out_.iterations = it_;
    if (o_.record_history) out_.history.assign(f_all_.begin() + 1, f_all_.end());
    out_.row_residuals = RowResidualSquaredNorms(A_, W_, H);
    out_.objective = out_.row_residuals.sum();
    out_.W = std::move(W_);
    out_.H = std::move(H);
    return std::move(out_);
  }

  const MatrixXd& A_;
  const double a2_;
  const NnmfOptions& o_;
  const Index m_, n_, l_;
  const bool sparse_;
  const double target_;
  HKernel kernel_ = HKernel::kHals;
  int h_sweeps_ = 1;
  MatrixXd W_, Ht_, Htbuf_;  // H is held transposed: Ht = Hᵀ (n×l)
  VectorXd scale_, ones_;    // H_true = diag(scale_)·Ht_ᵀ
  Stats st_, cand_;
  double f_ = 0.0;
  std::vector<double> f_all_;  // f_all_[k] = f after iteration k (k = 0: start)
  int it_ = 0;
  RunOutput out_;
};

}  // namespace

std::string AlgorithmName(const NnmfOptions& o) {
  if (o.sparseness_w) {
    return o.h_update == NnmfHUpdate::kHals ? "hoyer-pg+hals" : "hoyer-pg+mu";
  }
  const std::string base = o.unconstrained_solver == NnmfUnconstrainedSolver::kHals ? "hals" : "mu";
  const bool extrapolated = o.extrapolate && o.unconstrained_solver == NnmfUnconstrainedSolver::kHals;
  return extrapolated ? base + "+extrapolation" : base;
}

RunOutput RunOnce(const MatrixXd& A, double a2, const NnmfOptions& o, uint64_t seed,
                  bool svd_start) {
  return Run(A, a2, o, seed, svd_start).Solve();
}

}  // namespace nnmf_detail
}  // namespace msk
