// CMA-ES with IPOP restarts, on Eigen, after N. Hansen, "The CMA Evolution Strategy: A
// Tutorial", arXiv:1604.00772 (2016); equation numbers below are that text's.
//
// One generation g, with mean m, step size sigma, covariance C = B D^2 B^T:
//   sample     z_k ~ N(0, I),  y_k = B D z_k,  x_k = m + sigma y_k,  k = 1..lambda   (38)-(40)
//   rank       x_{1:lambda} best ... x_{lambda:lambda} worst (ties: lower k first)
//   mean       <y>_w = sum_{i<=mu} w_i y_{i:lambda},  m <- m + c_m sigma <y>_w        (41), (42)
//   sigma path p_s <- (1 - c_s) p_s + sqrt(c_s (2 - c_s) mu_eff) C^(-1/2) <y>_w         (43)
//   step size  sigma <- sigma exp((c_s / d_s) (|p_s| / E|N(0,I)| - 1))                  (44)
//   C path     h_s = [|p_s| / sqrt(1 - (1 - c_s)^(2 (g + 1))) < (1.4 + 2 / (n + 1)) E|N(0,I)|]
//              p_c <- (1 - c_c) p_c + h_s sqrt(c_c (2 - c_c) mu_eff) <y>_w               (45)
//   weights    w°_i = w_i if w_i >= 0, else w_i n / |C^(-1/2) y_{i:lambda}|^2           (46)
//   covariance C <- (1 + c_1 delta(h_s) - c_1 - c_mu sum_j w_j) C + c_1 p_c p_c^T
//                   + c_mu sum_{i<=lambda} w°_i y_{i:lambda} y_{i:lambda}^T,
//              delta(h_s) = (1 - h_s) c_c (2 - c_c)                                      (47)
// C^(-1/2) y_k is B z_k exactly, so the stored z_k serve for (43) and (46).
//
// Default strategy parameters (Table 1, eqs (48)-(58)), computed by cmaes_parameters():
//   lambda = 4 + floor(3 ln n), mu = floor(lambda / 2)                                  (48)
//   w'_i = ln((lambda + 1) / 2) - ln i,  i = 1..lambda                                 (49)
//   mu_eff = (sum_{i<=mu} w'_i)^2 / sum_{i<=mu} w'_i^2, mu_eff^- likewise over i > mu
//   c_1 = 2 / ((n + 1.3)^2 + mu_eff)                                                   (57)
//   c_mu = min(1 - c_1, 2 (mu_eff - 2 + 1/mu_eff) / ((n + 2)^2 + mu_eff))              (58)
//   alpha_mu^- = 1 + c_1 / c_mu,  alpha_mueff^- = 1 + 2 mu_eff^- / (mu_eff + 2),
//   alpha_posdef^- = (1 - c_1 - c_mu) / (n c_mu)                                       (50)-(52)
//   w_i = w'_i / sum|w'_j|^+ if w'_i >= 0, else
//         min(alpha_mu^-, alpha_mueff^-, alpha_posdef^-) w'_i / sum|w'_j|^-           (53)
//   c_m = 1                                                                            (54)
//   c_s = (mu_eff + 2) / (n + mu_eff + 5),
//   d_s = 1 + 2 max(0, sqrt((mu_eff - 1) / (n + 1)) - 1) + c_s                         (55)
//   c_c = (4 + mu_eff / n) / (n + 4 + 2 mu_eff / n)                                    (56)
//   E|N(0,I)| = sqrt(2) Gamma((n + 1) / 2) / Gamma(n / 2), exact (the tutorial's
//   sqrt(n) (1 - 1/(4n) + 1/(21 n^2)) is its approximation).
// Weights: the tutorial's active (negative) weights by default, so the worst half of each
// generation shrinks the variance along its directions; CmaesWeights::kPositive zeroes them (the
// classic (mu/mu_w, lambda)-CMA-ES with sum w = 1). pycma adds 1/4 to the numerator of c_mu
// ("rankmu_offset"); we keep the tutorial's (58).
//
// Eigendecomposition of C (Eigen's SelfAdjointEigenSolver) is lazy, as the tutorial advises for
// O(n^2) work per sample: redone only every max(1, floor(1 / (10 n (c_1 + c_mu)))) generations,
// and the stale B, D are used consistently for sampling and for C^(-1/2) in the meantime.
//
// Termination criteria: each ends a run and, under IPOP, triggers a restart. They are those of
// Auger & Hansen (2005), Hansen's cmaes.m and pycma; defaults in CmaesTermination (tolfun 1e-12
// and tolx 1e-11 sigma0 as in cmaes.m, tolfunhist 1e-12 and tolupsigma 1e20 as in pycma,
// conditioncov 1e14 in all three). In the genotype space described below:
//   tolfun       range of the best costs of the last 10 + ceil(30 n / lambda) generations and of
//                all costs of this one < tol_fun (from the second generation on)
//   tolfunhist   range of the best costs of the last 10 + ceil(30 n / lambda) generations
//                < tol_fun_hist (history full)
//   tolx         sigma |p_c,i| < tol_x sigma0 and sigma sqrt(C_ii) < tol_x sigma0 for every i
//   tolupsigma   sigma / sigma0 > tol_up_sigma sqrt(max eig C): sigma creeps up without effect
//   conditioncov cond(C) > max_condition, or C no longer numerically positive definite
//   noeffectaxis m unchanged by adding 0.1 sigma d_i b_i, principal axis i = g mod n
//   noeffectcoord m_i unchanged by adding 0.2 sigma sqrt(C_ii), for some i
//   stagnation   after at least 120 + 30 n / lambda generations, the medians of the most recent 20
//                generations' best and median costs are both no better than those of the 20
//                oldest generations of a window of the last max(120 + 30 n / lambda, 0.2 g)
//                generations (modelled on cmaes.m's stagnation test)
// cmaes.m only warns and enlarges sigma on noeffectaxis / noeffectcoord; like pycma and Auger &
// Hansen we end the run, since a restart is the better use of a tuning budget.
//
// IPOP (Auger & Hansen, "A Restart CMA Evolution Strategy With Increasing Population Size", CEC
// 2005): when a run terminates, CMA-ES restarts with lambda doubled, sigma = sigma0, a fresh
// C = I, and a mean drawn uniformly in the box from the run's restart stream.
//
// Bounds: pycma's BoundTransform idea (pycma.transformations.BoxConstraintsLinQuadTransformation).
// The distribution lives in an unbounded, normalised genotype space u (u_i = 0 and 1 are the
// bounds, so sigma0 = initial_step_fraction is a fraction of every width and C starts at I). A
// point is mapped into the box coordinate-wise by a C^1 periodic map: identity on [a, 1 - a],
// quadratic on [-a, a] and [1 - a, 1 + a] (value on the bound and slope 0 at -a and 1 + a),
// mirrored at -a and 1 + a and so periodic with period 2 (1 + 2 a). Why this and not repair with
// a penalty (Hansen 2009): inside the box, away from the margins, the map is the identity and the
// search distribution is exactly CMA-ES's; no sample is rejected or resampled, no penalty weight
// has to be tuned against the cost scale (the tuner's costs have no natural scale), and f(T(u))
// stays smooth, so CMA-ES's rank-based updates see an ordinary unconstrained problem whose
// minimiser on a bound becomes a smooth interior minimiser in u. We take a = 0.05 of each width,
// not pycma's (1 + |bound|) / 20, so that the transform commutes with rescaling the box (the
// gains live on very different scales).
//
// Budget: a generation that does not fit in the remaining budget is evaluated on its first
// points only and the run ends (kBudget), so exactly max_evaluations points are used.
//
// Randomness: generation samples come from std::mt19937_64 seeded with
// derive_seed({seed, kSampleStream, restart}) and Boost's normal deviates; restart means from
// derive_seed({seed, kRestartStream}). Nothing else is random.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"
#include "tuner/optimizer.h"

namespace quadtune {

enum class CmaesWeights {
  kActive,    // Negative weights for the worse half, eq (53).
  kPositive,  // Positive weights only, w_i = 0 for i > mu.
};

// The strategy parameters of Table 1 for one (n, lambda).
struct CmaesParameters {
  int dimension = 0;          // n.
  int lambda = 0;             // Population size.
  int mu = 0;                 // Number of positive weights, floor(lambda / 2).
  Eigen::VectorXd weights;    // w_1 >= ... >= w_lambda, eq (53); the first mu sum to 1.
  double mu_eff = 0.0;        // Variance-effective selection mass of the positive weights.
  double mu_eff_minus = 0.0;  // The same of the negative weights (0 when there are none).
  double c_m = 1.0;           // Mean learning rate, eq (54).
  double c_sigma = 0.0;       // Step-size cumulation, eq (55).
  double d_sigma = 0.0;       // Step-size damping, eq (55).
  double c_c = 0.0;           // Rank-one cumulation, eq (56).
  double c_1 = 0.0;           // Rank-one learning rate, eq (57).
  double c_mu = 0.0;          // Rank-mu learning rate, eq (58).
  double chi_n = 0.0;         // E|N(0, I)|.
  int eigen_gap = 1;          // Generations between eigendecompositions.
};

// 4 + floor(3 ln n), eq (48). n >= 1.
int default_population_size(int dimension);

// E|N(0, I_n)| = sqrt(2) Gamma((n + 1) / 2) / Gamma(n / 2), by the recurrence
// r(n + 2) = r(n) (n + 1) / n on r(n) = Gamma((n + 1) / 2) / Gamma(n / 2) (no lgamma, whose
// glibc version writes the global signgam).
double expected_norm_of_standard_normal(int dimension);

// Table 1 for (n, lambda); lambda <= 0 means the default. Throws std::invalid_argument for
// n < 1 or lambda < 2.
CmaesParameters cmaes_parameters(int dimension, int lambda = 0,
                                 CmaesWeights weights = CmaesWeights::kActive);

// Termination thresholds; a criterion is off when its threshold is <= 0 (or its flag false).
struct CmaesTermination {
  double tol_fun = 1e-12;       // tolfun.
  double tol_fun_hist = 1e-12;  // tolfunhist.
  double tol_x = 1e-11;         // tolx, in units of sigma0.
  double tol_up_sigma = 1e20;   // tolupsigma.
  double max_condition = 1e14;  // conditioncov.
  bool no_effect_axis = true;   // noeffectaxis.
  bool no_effect_coord = true;  // noeffectcoord.
  bool stagnation = true;       // stagnation.
};

enum class CmaesCriterion {
  kNone,
  kTolFun,
  kTolFunHist,
  kTolX,
  kTolUpSigma,
  kConditionCov,
  kNoEffectAxis,
  kNoEffectCoord,
  kStagnation,
};
// "none", "tolfun", "tolfunhist", "tolx", "tolupsigma", "conditioncov", "noeffectaxis",
// "noeffectcoord", "stagnation".
const char* to_string(CmaesCriterion criterion);

// One CMA-ES run in ask/tell form on an unbounded space.
class CmaesState {
 public:
  // Throws std::invalid_argument if mean's size is not params.dimension or sigma <= 0.
  CmaesState(CmaesParameters params, const Eigen::VectorXd& mean, double sigma, std::uint64_t seed,
             CmaesTermination termination = {});

  // Samples the lambda points of this generation, eqs (38)-(40). Asking again before tell()
  // returns the same points.
  const std::vector<Eigen::VectorXd>& ask();
  // Updates m, sigma, p_sigma, p_c and C from the costs of the points of the last ask(), in
  // their order, eqs (41)-(47); then checks the termination criteria. Throws std::logic_error
  // without a pending ask() and std::invalid_argument if costs.size() != lambda.
  void tell(const std::vector<double>& costs);

  // The criterion that ended the run at the last tell(), or kNone.
  CmaesCriterion criterion() const { return criterion_; }

  const CmaesParameters& parameters() const { return params_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  double sigma() const { return sigma_; }
  const Eigen::MatrixXd& covariance() const { return C_; }
  long generation() const { return generation_; }  // Completed tell()s.
  // Condition number of C from the latest eigendecomposition.
  double condition() const;

 private:
  void update_eigensystem();
  CmaesCriterion check_termination(const std::vector<double>& sorted_costs);

  CmaesParameters params_;
  CmaesTermination termination_;
  double sigma0_;
  RandomEngine engine_;
  NormalSampler normal_;

  Eigen::VectorXd mean_;
  double sigma_;
  Eigen::MatrixXd C_;
  Eigen::MatrixXd B_;        // Eigenvectors of C, columns.
  Eigen::VectorXd D_;        // Square roots of the eigenvalues of C.
  Eigen::VectorXd p_sigma_;  // Conjugate evolution path.
  Eigen::VectorXd p_c_;      // Evolution path.
  long generation_ = 0;
  long eigen_generation_ = 0;  // generation_ at the last eigendecomposition.
  bool eigen_failed_ = false;  // C was not numerically positive definite.

  bool asked_ = false;
  std::vector<Eigen::VectorXd> z_;  // N(0, I) draws of the pending generation.
  std::vector<Eigen::VectorXd> y_;  // B D z.
  std::vector<Eigen::VectorXd> x_;  // m + sigma y.

  std::deque<double> best_history_;       // Best cost per generation, newest last (tolfun).
  std::deque<double> stagnation_best_;    // Best cost per generation (stagnation).
  std::deque<double> stagnation_median_;  // Median cost per generation (stagnation).
  CmaesCriterion criterion_ = CmaesCriterion::kNone;
};

// The map between the box and the unbounded genotype space described in the header comment.
class PeriodicBoxTransform {
 public:
  explicit PeriodicBoxTransform(const Box& box, double margin = 0.05);
  // Into the box; every coordinate lands in [lower_i, upper_i].
  Eigen::VectorXd to_box(const Eigen::VectorXd& genotype) const;
  // A genotype that maps to x (x inside the box); the one in [-margin, 1 + margin].
  Eigen::VectorXd to_genotype(const Eigen::VectorXd& x) const;

 private:
  double unit_to_box(double u) const;  // Normalised coordinate -> [0, 1].
  Box box_;
  double a_;  // Quadratic margin, as a fraction of the width.
};

struct CmaesOptions {
  int population_size = 0;  // lambda of the first run; <= 0: 4 + floor(3 ln n).
  CmaesWeights weights = CmaesWeights::kActive;
  int max_restarts = 9;       // IPOP restarts after the first run (lambda up to 512 lambda0).
  int population_growth = 2;  // lambda factor per restart (capped at 65536 points).
  CmaesTermination termination;

  // Throws std::invalid_argument naming the field: population_size 1, max_restarts < 0,
  // population_growth < 1.
  void validate() const;
};

// What one run (the first, or a restart) did, for logs and tests.
struct CmaesRunRecord {
  int restart = 0;  // 0 for the first run.
  int lambda = 0;
  Eigen::VectorXd start_mean;  // Where the run's mean started, a point of the box.
  long generations = 0;
  long evaluations = 0;                              // Points evaluated in this run.
  double best_cost = 0.0;                            // Best cost seen in this run.
  CmaesCriterion criterion = CmaesCriterion::kNone;  // kNone if the run was cut short.
};

class CmaesOptimizer final : public Optimizer {
 public:
  explicit CmaesOptimizer(CmaesOptions options = {});
  std::string name() const override { return "cmaes"; }
  OptimizerResult minimize(const BatchObjective& objective, const Eigen::VectorXd& start,
                           const Box& bounds, const OptimizerSettings& settings) override;
  // The runs of the last minimize(), first run first.
  const std::vector<CmaesRunRecord>& run_log() const { return run_log_; }

 private:
  CmaesOptions options_;
  std::vector<CmaesRunRecord> run_log_;
};

}  // namespace quadtune
