// NLopt's derivative-free algorithms behind the Optimizer interface (S. G. Johnson, The NLopt
// nonlinear-optimization package, https://github.com/stevengj/nlopt), through its C API.
//
//   name        NLopt algorithm     kind
//   bobyqa      LN_BOBYQA           local, quadratic trust-region models (Powell 2009)
//   cobyla      LN_COBYLA           local, linear trust-region models (Powell 1994)
//   sbplx       LN_SBPLX            local, Nelder-Mead on subspaces (Rowan's Subplex)
//   neldermead  LN_NELDERMEAD       local, the simplex method
//   praxis      LN_PRAXIS           local, Brent's principal axis (uses random numbers)
//   crs2        GN_CRS2_LM          global, controlled random search with local mutation
//   isres       GN_ISRES            global, improved stochastic ranking evolution strategy
//   esch        GN_ESCH             global, da Silva Santos et al.'s evolutionary algorithm
//   direct-l    GN_DIRECT_L         global, locally biased dividing rectangles (deterministic)
//   mlsl        G_MLSL_LDS          global, multi-level single linkage from a Sobol sequence,
//                                   each local search by NloptOptions::local_algorithm
// MLSL's local optimiser defaults to BOBYQA: it is the most evaluation-frugal of NLopt's
// bounded derivative-free local methods on smooth costs; its local searches stop on
// local_relative_ftol / local_relative_xtol, since without a tolerance the first local search
// would take the whole budget and MLSL would never leave its first basin.
//
// Around NLopt (pagmo2's pattern): the callback evaluates one point at a time through an
// EvaluationLedger, which keeps the best point itself (a forced stop loses NLopt's). Every
// exception from the objective is caught in the callback, NLopt is stopped with
// nlopt_force_stop, and the exception is rethrown after nlopt_optimize has returned. The
// wrapper enforces the budget itself too: NLopt's maxeval is set, but CRS2 asks for points past
// it. NLopt counts toward maxeval the points its bound wrapper answers with +inf without calling
// us (PRAXIS's proposals outside the box), so it can stop with MAXEVAL_REACHED short of the budget:
// then the wrapper restarts the algorithm from the best point with the budget left (restart k
// seeded with derive_seed({seed, kNloptStream, k})), until the budget is used or the algorithm
// ends for a reason of its own; the detail says how many proposals NLopt counted without an
// evaluation and how many restarts there were. It polls stop_requested before every evaluation. A
// point NLopt proposes outside the bounds is clamped into them before evaluation and counted in the
// result's detail (none of these algorithms is expected to do so; PRAXIS enforces bounds by
// returning +inf without calling us). A non-finite proposal (PRAXIS can break down into NaN next to
// a bound) is not evaluated; the run ends there as kConverged. NLopt's result codes are stop
// reasons, not errors, except NLOPT_INVALID_ARGS (std::invalid_argument) and NLOPT_OUT_OF_MEMORY
// (std::bad_alloc); NLOPT_FAILURE and NLOPT_ROUNDOFF_LIMITED end the run as kConverged with the
// code in the detail, keeping the best point.
//
// NLopt's random generator is global: nlopt_srand(derive_seed({seed, kNloptStream})) is called
// before every run, so a run is reproducible. The generator's state is thread-local in Debian's
// libnlopt (its TLS segment holds the Mersenne Twister), so runs on different threads do not
// disturb each other; two runs must not interleave on one thread.
// initial_step_fraction times each width is NLopt's initial step (and MLSL's local one);
// target_value is NLopt's stopval.
#pragma once

#include <string>
#include <vector>

#include "tuner/optimizer.h"

namespace quadtune {

struct NloptOptions {
  std::string local_algorithm = "bobyqa";  // MLSL only: bobyqa, cobyla, sbplx, neldermead, praxis.
  double local_relative_ftol = 1e-10;      // MLSL local search ends when |df| <= tol |f|.
  double local_relative_xtol = 1e-8;       // ... or when |dx_i| <= tol |x_i| for every i.
  // The top-level algorithm's own tolerances, in the same sense; 0 (off) by default so that a
  // local method polishes until the budget is used.
  double relative_ftol = 0.0;
  double relative_xtol = 0.0;
  unsigned population = 0;  // CRS2, ISRES, ESCH, MLSL population; 0 leaves NLopt's default.

  // Throws std::invalid_argument naming the field: an unknown local algorithm, a negative or
  // non-finite tolerance.
  void validate() const;
};

class NloptOptimizer final : public Optimizer {
 public:
  // Throws std::invalid_argument for a name not in nlopt_optimizer_names() or bad options.
  explicit NloptOptimizer(std::string name, NloptOptions options = {});
  std::string name() const override { return name_; }
  OptimizerResult minimize(const BatchObjective& objective, const Eigen::VectorXd& start,
                           const Box& bounds, const OptimizerSettings& settings) override;

 private:
  std::string name_;
  NloptOptions options_;
};

// The names in the table above, in its order.
std::vector<std::string> nlopt_optimizer_names();

}  // namespace quadtune
