#include "tuner/cmaes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "tuner/random_search.h"

namespace quadtune {

namespace {

// Stream tags, so that the sampling and restart streams of one seed are unrelated.
constexpr std::uint64_t kSampleStream = 0x636d61657373ULL;   // "cmaess"
constexpr std::uint64_t kRestartStream = 0x636d61657372ULL;  // "cmaesr"

constexpr double kInf = std::numeric_limits<double>::infinity();

// NaN ranks last, so a broken cost never steers the mean; stable so ties keep sample order.
std::vector<int> rank_order(const std::vector<double>& costs) {
  std::vector<int> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&costs](int k) {
    const double c = costs[static_cast<std::size_t>(k)];
    return std::isnan(c) ? kInf : c;
  };
  std::stable_sort(order.begin(), order.end(), [&key](int a, int b) { return key(a) < key(b); });
  return order;
}

double median_of(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 == 1 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

template <typename Container>
double range_of(const Container& values) {
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *hi - *lo;
}

}  // namespace

int default_population_size(int dimension) {
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(dimension))));
}

double expected_norm_of_standard_normal(int dimension) {
  // r(1) = Gamma(1) / Gamma(1/2) = 1 / sqrt(pi), r(2) = Gamma(3/2) / Gamma(1) = sqrt(pi) / 2.
  const double sqrt_pi = std::sqrt(std::acos(-1.0));
  double r = dimension % 2 == 1 ? 1.0 / sqrt_pi : 0.5 * sqrt_pi;
  for (int m = 2 - dimension % 2; m + 2 <= dimension; m += 2) {
    r *= static_cast<double>(m + 1) / static_cast<double>(m);
  }
  return std::sqrt(2.0) * r;
}

CmaesParameters cmaes_parameters(int dimension, int lambda, CmaesWeights weights) {
  if (dimension < 1) {
    throw std::invalid_argument(fmt::format("dimension = {}: must be >= 1", dimension));
  }
  if (lambda <= 0) lambda = default_population_size(dimension);
  if (lambda < 2) {
    throw std::invalid_argument(fmt::format("population size = {}: must be >= 2", lambda));
  }
  CmaesParameters p;
  const double n = dimension;
  p.dimension = dimension;
  p.lambda = lambda;
  p.mu = lambda / 2;

  // (49): w'_i = ln((lambda + 1) / 2) - ln i.
  Eigen::VectorXd raw(lambda);
  for (int i = 0; i < lambda; ++i) raw[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  const Eigen::VectorXd positive = raw.head(p.mu);
  const Eigen::VectorXd negative = raw.tail(lambda - p.mu);
  p.mu_eff = positive.sum() * positive.sum() / positive.squaredNorm();
  p.mu_eff_minus =
      negative.squaredNorm() > 0.0 ? negative.sum() * negative.sum() / negative.squaredNorm() : 0.0;

  p.c_sigma = (p.mu_eff + 2.0) / (n + p.mu_eff + 5.0);  // (55)
  p.d_sigma =
      1.0 + 2.0 * std::max(0.0, std::sqrt((p.mu_eff - 1.0) / (n + 1.0)) - 1.0) + p.c_sigma;  // (55)
  p.c_c = (4.0 + p.mu_eff / n) / (n + 4.0 + 2.0 * p.mu_eff / n);                             // (56)
  constexpr double kAlphaCov = 2.0;
  p.c_1 = kAlphaCov / ((n + 1.3) * (n + 1.3) + p.mu_eff);  // (57)
  p.c_mu = std::min(1.0 - p.c_1, kAlphaCov * (p.mu_eff - 2.0 + 1.0 / p.mu_eff) /
                                     ((n + 2.0) * (n + 2.0) + kAlphaCov * p.mu_eff / 2.0));  // (58)
  p.c_m = 1.0;                                                                               // (54)
  p.chi_n = expected_norm_of_standard_normal(dimension);

  // (50)-(53). With c_mu = 0 (mu_eff = 1) the negative weights have no effect; the divisions
  // then give +inf and the min picks alpha_mueff^-.
  const double positive_sum = raw.cwiseMax(0.0).sum();
  const double negative_sum = -raw.cwiseMin(0.0).sum();
  double alpha_minus = 0.0;
  if (weights == CmaesWeights::kActive && negative_sum > 0.0) {
    const double alpha_mu = 1.0 + p.c_1 / p.c_mu;                               // (50)
    const double alpha_mu_eff = 1.0 + 2.0 * p.mu_eff_minus / (p.mu_eff + 2.0);  // (51)
    const double alpha_posdef = (1.0 - p.c_1 - p.c_mu) / (n * p.c_mu);          // (52)
    alpha_minus = std::min({alpha_mu, alpha_mu_eff, alpha_posdef});
  }
  p.weights.resize(lambda);
  for (int i = 0; i < lambda; ++i) {
    p.weights[i] = raw[i] >= 0.0 ? raw[i] / positive_sum : alpha_minus * raw[i] / negative_sum;
  }

  const double gap = std::floor(1.0 / (10.0 * n * (p.c_1 + p.c_mu)));
  p.eigen_gap = static_cast<int>(std::clamp(gap, 1.0, 1e6));
  return p;
}

const char* to_string(CmaesCriterion criterion) {
  switch (criterion) {
    case CmaesCriterion::kNone:
      return "none";
    case CmaesCriterion::kTolFun:
      return "tolfun";
    case CmaesCriterion::kTolFunHist:
      return "tolfunhist";
    case CmaesCriterion::kTolX:
      return "tolx";
    case CmaesCriterion::kTolUpSigma:
      return "tolupsigma";
    case CmaesCriterion::kConditionCov:
      return "conditioncov";
    case CmaesCriterion::kNoEffectAxis:
      return "noeffectaxis";
    case CmaesCriterion::kNoEffectCoord:
      return "noeffectcoord";
    case CmaesCriterion::kStagnation:
      return "stagnation";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// CmaesState

CmaesState::CmaesState(CmaesParameters params, const Eigen::VectorXd& mean, double sigma,
                       std::uint64_t seed, CmaesTermination termination)
    : params_(std::move(params)),
      termination_(termination),
      sigma0_(sigma),
      engine_(seed),
      mean_(mean),
      sigma_(sigma) {
  const int n = params_.dimension;
  if (mean.size() != n) {
    throw std::invalid_argument(
        fmt::format("mean has {} entries, the parameters are for n = {}", mean.size(), n));
  }
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument(fmt::format("sigma = {}: must be finite and > 0", sigma));
  }
  C_ = Eigen::MatrixXd::Identity(n, n);
  B_ = Eigen::MatrixXd::Identity(n, n);
  D_ = Eigen::VectorXd::Ones(n);
  p_sigma_ = Eigen::VectorXd::Zero(n);
  p_c_ = Eigen::VectorXd::Zero(n);
}

const std::vector<Eigen::VectorXd>& CmaesState::ask() {
  if (asked_) return x_;
  const int n = params_.dimension;
  const auto lambda = static_cast<std::size_t>(params_.lambda);
  z_.resize(lambda);
  y_.resize(lambda);
  x_.resize(lambda);
  for (std::size_t k = 0; k < lambda; ++k) {
    z_[k].resize(n);
    for (int i = 0; i < n; ++i) z_[k][i] = normal_(engine_);
    y_[k] = B_ * D_.cwiseProduct(z_[k]);
    x_[k] = mean_ + sigma_ * y_[k];
  }
  asked_ = true;
  return x_;
}

void CmaesState::tell(const std::vector<double>& costs) {
  if (!asked_) throw std::logic_error("CmaesState::tell without a pending ask");
  if (costs.size() != static_cast<std::size_t>(params_.lambda)) {
    throw std::invalid_argument(
        fmt::format("tell got {} costs for lambda = {}", costs.size(), params_.lambda));
  }
  const CmaesParameters& p = params_;
  const int n = p.dimension;
  const std::vector<int> order = rank_order(costs);
  auto ranked = [&order](const std::vector<Eigen::VectorXd>& v, int i) -> const Eigen::VectorXd& {
    return v[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
  };

  // (41)-(42); the same weights on z give B^T C^(-1/2) <y>_w.
  Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd z_w = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < p.mu; ++i) {
    y_w += p.weights[i] * ranked(y_, i);
    z_w += p.weights[i] * ranked(z_, i);
  }
  mean_ += p.c_m * sigma_ * y_w;

  // (43): C^(-1/2) <y>_w = B <z>_w with the B that sampled this generation.
  p_sigma_ = (1.0 - p.c_sigma) * p_sigma_ +
             std::sqrt(p.c_sigma * (2.0 - p.c_sigma) * p.mu_eff) * (B_ * z_w);
  const double p_sigma_norm = p_sigma_.norm();

  // (45): h_sigma stalls p_c while |p_sigma| is large, i.e. while sigma is far too small in a
  // nearly linear landscape, so that the axes of C do not grow too fast meanwhile.
  const double bias =
      std::sqrt(1.0 - std::pow(1.0 - p.c_sigma, 2.0 * static_cast<double>(generation_ + 1)));
  const bool h_sigma = p_sigma_norm / bias < (1.4 + 2.0 / (n + 1.0)) * p.chi_n;
  p_c_ = (1.0 - p.c_c) * p_c_;
  if (h_sigma) p_c_ += std::sqrt(p.c_c * (2.0 - p.c_c) * p.mu_eff) * y_w;

  // (46)-(47). delta(h_sigma) compensates the variance p_c loses while it is stalled.
  const double delta = h_sigma ? 0.0 : p.c_c * (2.0 - p.c_c);
  C_ *= 1.0 + p.c_1 * delta - p.c_1 - p.c_mu * p.weights.sum();
  C_.noalias() += p.c_1 * (p_c_ * p_c_.transpose());
  for (int i = 0; i < p.lambda; ++i) {
    double w = p.weights[i];
    if (w == 0.0) continue;
    // (46): a negative weight is rescaled by n / |C^(-1/2) y|^2 = n / |z|^2, so that a bad step
    // shrinks C by its direction, not its length; with alpha_posdef^- this keeps C positive
    // definite.
    if (w < 0.0) w *= n / ranked(z_, i).squaredNorm();
    const Eigen::VectorXd& y = ranked(y_, i);
    C_.noalias() += (p.c_mu * w) * (y * y.transpose());
  }
  // The vectorised outer products round (i, j) and (j, i) differently; mirror the lower
  // triangle (the one the eigensolver reads) so that C is exactly symmetric.
  C_ = C_.selfadjointView<Eigen::Lower>();

  // (44).
  sigma_ *= std::exp((p.c_sigma / p.d_sigma) * (p_sigma_norm / p.chi_n - 1.0));

  ++generation_;
  asked_ = false;
  update_eigensystem();

  std::vector<double> sorted(costs.size());
  for (std::size_t k = 0; k < costs.size(); ++k) {
    const double c = costs[static_cast<std::size_t>(order[k])];
    sorted[k] = std::isnan(c) ? kInf : c;
  }
  criterion_ = check_termination(sorted);
}

void CmaesState::update_eigensystem() {
  if (generation_ - eigen_generation_ < params_.eigen_gap) return;
  eigen_generation_ = generation_;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(C_);
  // Active CMA keeps C positive definite in exact arithmetic; numerically it can fail only near
  // the conditioncov limit, where the run ends anyway. Keep the last good B, D for that case.
  if (solver.info() != Eigen::Success || !(solver.eigenvalues().minCoeff() > 0.0) ||
      !solver.eigenvalues().allFinite()) {
    eigen_failed_ = true;
    return;
  }
  B_ = solver.eigenvectors();
  D_ = solver.eigenvalues().cwiseSqrt();
}

double CmaesState::condition() const {
  const double ratio = D_.maxCoeff() / D_.minCoeff();
  return ratio * ratio;
}

CmaesCriterion CmaesState::check_termination(const std::vector<double>& sorted_costs) {
  const CmaesTermination& t = termination_;
  const int n = params_.dimension;
  const int lambda = params_.lambda;

  const auto history_length = static_cast<std::size_t>(
      10 + static_cast<int>(std::ceil(30.0 * n / static_cast<double>(lambda))));
  best_history_.push_back(sorted_costs.front());
  if (best_history_.size() > history_length) best_history_.pop_front();

  constexpr std::size_t kStagnationKept = 20000;  // cmaes.m's cap on the window.
  stagnation_best_.push_back(sorted_costs.front());
  stagnation_median_.push_back(median_of(sorted_costs));
  if (stagnation_best_.size() > kStagnationKept) {
    stagnation_best_.pop_front();
    stagnation_median_.pop_front();
  }

  if (eigen_failed_) return CmaesCriterion::kConditionCov;

  if (t.tol_fun > 0.0 && generation_ > 1) {
    const double range = std::max(*std::max_element(best_history_.begin(), best_history_.end()),
                                  sorted_costs.back()) -
                         std::min(*std::min_element(best_history_.begin(), best_history_.end()),
                                  sorted_costs.front());
    if (range < t.tol_fun) return CmaesCriterion::kTolFun;
  }
  if (t.tol_fun_hist > 0.0 && best_history_.size() == history_length &&
      range_of(best_history_) < t.tol_fun_hist) {
    return CmaesCriterion::kTolFunHist;
  }
  if (t.tol_x > 0.0) {
    const double tol = t.tol_x * sigma0_;
    if ((sigma_ * p_c_.array().abs() < tol).all() &&
        (sigma_ * C_.diagonal().array().sqrt() < tol).all()) {
      return CmaesCriterion::kTolX;
    }
  }
  if (t.tol_up_sigma > 0.0 && sigma_ / sigma0_ > t.tol_up_sigma * D_.maxCoeff()) {
    return CmaesCriterion::kTolUpSigma;
  }
  if (t.max_condition > 0.0 && condition() > t.max_condition) {
    return CmaesCriterion::kConditionCov;
  }
  if (t.no_effect_axis) {
    const auto i = static_cast<Eigen::Index>(generation_ % n);
    if ((mean_ + 0.1 * sigma_ * D_[i] * B_.col(i)) == mean_) return CmaesCriterion::kNoEffectAxis;
  }
  if (t.no_effect_coord) {
    const Eigen::ArrayXd shifted = mean_.array() + 0.2 * sigma_ * C_.diagonal().array().sqrt();
    if ((shifted == mean_.array()).any()) return CmaesCriterion::kNoEffectCoord;
  }
  if (t.stagnation) {
    const double minimum = 120.0 + 30.0 * n / static_cast<double>(lambda);
    const auto window = static_cast<std::size_t>(
        std::ceil(std::max(minimum, 0.2 * static_cast<double>(generation_))));
    constexpr std::size_t kEnds = 20;
    if (static_cast<double>(generation_) >= minimum && stagnation_best_.size() >= window) {
      auto ends_median = [&](const std::deque<double>& h, bool recent) {
        const auto begin = recent ? h.end() - kEnds : h.end() - static_cast<long>(window);
        return median_of(std::vector<double>(begin, begin + kEnds));
      };
      if (ends_median(stagnation_best_, true) >= ends_median(stagnation_best_, false) &&
          ends_median(stagnation_median_, true) >= ends_median(stagnation_median_, false)) {
        return CmaesCriterion::kStagnation;
      }
    }
  }
  return CmaesCriterion::kNone;
}

// ---------------------------------------------------------------------------------------------
// PeriodicBoxTransform

PeriodicBoxTransform::PeriodicBoxTransform(const Box& box, double margin) : box_(box), a_(margin) {
  if (!(margin > 0.0 && margin <= 0.5)) {
    throw std::invalid_argument(fmt::format("margin = {}: must be in (0, 0.5]", margin));
  }
}

double PeriodicBoxTransform::unit_to_box(double u) const {
  const double a = a_;
  double v = u;
  if (!(u >= -a && u <= 1.0 + a)) {
    // Fold R onto [-a, 1 + a] by mirroring at both ends: a triangle wave of period 2 (1 + 2a).
    const double length = 1.0 + 2.0 * a;
    double t = std::fmod(u + a, 2.0 * length);
    if (t < 0.0) t += 2.0 * length;
    if (t > length) t = 2.0 * length - t;
    v = t - a;
  }
  if (v < a) return (v + a) * (v + a) / (4.0 * a);
  if (v > 1.0 - a) return 1.0 - (1.0 + a - v) * (1.0 + a - v) / (4.0 * a);
  return v;
}

Eigen::VectorXd PeriodicBoxTransform::to_box(const Eigen::VectorXd& genotype) const {
  Eigen::VectorXd x(genotype.size());
  for (Eigen::Index i = 0; i < genotype.size(); ++i) {
    const double width = box_.upper[i] - box_.lower[i];
    // The clamp only catches rounding: unit_to_box is in [0, 1].
    x[i] =
        std::clamp(box_.lower[i] + width * unit_to_box(genotype[i]), box_.lower[i], box_.upper[i]);
  }
  return x;
}

Eigen::VectorXd PeriodicBoxTransform::to_genotype(const Eigen::VectorXd& x) const {
  const double a = a_;
  Eigen::VectorXd u(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double width = box_.upper[i] - box_.lower[i];
    const double s = std::clamp((x[i] - box_.lower[i]) / width, 0.0, 1.0);
    if (s < a) {
      u[i] = -a + 2.0 * std::sqrt(a * s);
    } else if (s > 1.0 - a) {
      u[i] = 1.0 + a - 2.0 * std::sqrt(a * (1.0 - s));
    } else {
      u[i] = s;
    }
  }
  return u;
}

// ---------------------------------------------------------------------------------------------
// CmaesOptimizer

void CmaesOptions::validate() const {
  if (population_size == 1) {
    throw std::invalid_argument("population_size = 1: must be >= 2 (or <= 0 for the default)");
  }
  if (max_restarts < 0) {
    throw std::invalid_argument(fmt::format("max_restarts = {}: must be >= 0", max_restarts));
  }
  if (population_growth < 1) {
    throw std::invalid_argument(
        fmt::format("population_growth = {}: must be >= 1", population_growth));
  }
}

CmaesOptimizer::CmaesOptimizer(CmaesOptions options) : options_(options) { options_.validate(); }

OptimizerResult CmaesOptimizer::minimize(const BatchObjective& objective,
                                         const Eigen::VectorXd& start, const Box& bounds,
                                         const OptimizerSettings& settings) {
  validate_problem(start, bounds, settings);
  run_log_.clear();
  EvaluationLedger ledger(objective, bounds, settings, start);
  const PeriodicBoxTransform transform(bounds);
  RandomEngine restart_engine(derive_seed({settings.seed, kRestartStream}));
  const int n = bounds.dimension();

  int lambda = options_.population_size > 0 ? options_.population_size : default_population_size(n);
  Eigen::VectorXd genotype_mean = transform.to_genotype(start);
  std::vector<Eigen::VectorXd> phenotypes;
  std::vector<double> costs;

  auto detail = [this] {
    const CmaesRunRecord& run = run_log_.back();
    std::string text = fmt::format("IPOP restart {} (lambda {}), {} generations", run.restart,
                                   run.lambda, run.generations);
    if (run.criterion != CmaesCriterion::kNone) {
      text += fmt::format(", {}", to_string(run.criterion));
    }
    return text;
  };

  for (int restart = 0;; ++restart) {
    // The genotype is normalised by the widths, so sigma0 is the fraction itself.
    CmaesState state(
        cmaes_parameters(n, lambda, options_.weights), genotype_mean,
        settings.initial_step_fraction,
        derive_seed({settings.seed, kSampleStream, static_cast<std::uint64_t>(restart)}),
        options_.termination);
    run_log_.push_back(
        {restart, lambda, transform.to_box(genotype_mean), 0, 0, kInf, CmaesCriterion::kNone});
    CmaesRunRecord& run = run_log_.back();

    while (state.criterion() == CmaesCriterion::kNone) {
      if (const auto reason = ledger.should_stop()) return ledger.result(*reason, detail());
      const std::vector<Eigen::VectorXd>& genotypes = state.ask();
      // The last generation is cut to the budget; it is evaluated but not told.
      const auto count = static_cast<std::size_t>(std::min<long>(lambda, ledger.remaining()));
      phenotypes.resize(count);
      for (std::size_t k = 0; k < count; ++k) phenotypes[k] = transform.to_box(genotypes[k]);
      ledger.evaluate(phenotypes, costs);
      run.evaluations += static_cast<long>(count);
      for (double c : costs) run.best_cost = std::min(run.best_cost, c);
      if (count < static_cast<std::size_t>(lambda)) continue;  // should_stop() ends it.
      state.tell(costs);
      run.generations = state.generation();
    }
    run.criterion = state.criterion();

    // A run that ended on the target (or the budget) in the generation that also met a
    // criterion ends here, not after an empty restart.
    if (const auto reason = ledger.should_stop()) return ledger.result(*reason, detail());
    if (restart >= options_.max_restarts) return ledger.result(StopReason::kConverged, detail());
    // The cap only guards against overflow and memory for absurd restart counts.
    constexpr long kMaxPopulation = 1L << 16;
    lambda = static_cast<int>(
        std::min(static_cast<long>(lambda) * options_.population_growth, kMaxPopulation));
    // A point of the box itself (to_genotype reads its argument as one), not of the unit box.
    genotype_mean = transform.to_genotype(sample_uniform(bounds, restart_engine));
  }
}

}  // namespace quadtune
