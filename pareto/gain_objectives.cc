#include "pareto/gain_objectives.h"

#include <algorithm>
#include <functional>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "tuner/scenario_set.h"

namespace quadtune {

namespace {

constexpr GainObjective kAll[] = {GainObjective::kTracking,      GainObjective::kHeading,
                                  GainObjective::kSaturation,    GainObjective::kChattering,
                                  GainObjective::kWorstTracking, GainObjective::kCvarTracking};

// RMS position errors of the flights, largest first.
std::vector<double> tracking_errors_descending(std::span<const RolloutResult> flights) {
  std::vector<double> errors;
  for (const RolloutResult& f : flights) errors.push_back(f.metrics.rms_position_error_m);
  std::sort(errors.begin(), errors.end(), std::greater<>());
  return errors;
}

}  // namespace

const std::vector<std::string>& gain_objective_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const GainObjective o : kAll) n.push_back(to_string(o));
    return n;
  }();
  return names;
}

const char* to_string(GainObjective o) {
  switch (o) {
    case GainObjective::kTracking:
      return "tracking";
    case GainObjective::kHeading:
      return "heading";
    case GainObjective::kSaturation:
      return "saturation";
    case GainObjective::kChattering:
      return "chattering";
    case GainObjective::kWorstTracking:
      return "worst-tracking";
    case GainObjective::kCvarTracking:
      return "cvar-tracking";
  }
  return "unknown";
}

GainObjective objective_from_name(const std::string& name) {
  for (const GainObjective o : kAll) {
    if (name == to_string(o)) return o;
  }
  throw std::invalid_argument(fmt::format("'{}' is not an objective; objectives: {}", name,
                                          fmt::join(gain_objective_names(), ", ")));
}

std::string objective_list_problem(const std::string& list) {
  const std::string allowed = fmt::format("must be a comma list of at least two distinct of {}",
                                          fmt::join(gain_objective_names(), ", "));
  std::vector<std::string> seen;
  std::stringstream in(list);
  for (std::string entry; std::getline(in, entry, ',');) {
    const auto& names = gain_objective_names();
    if (std::find(names.begin(), names.end(), entry) == names.end()) {
      return fmt::format("'{}' is not an objective; {}", entry, allowed);
    }
    if (std::find(seen.begin(), seen.end(), entry) != seen.end()) {
      return fmt::format("'{}' is given twice; {}", entry, allowed);
    }
    seen.push_back(entry);
  }
  if (seen.size() < 2 || list.back() == ',') return allowed;
  return "";
}

std::vector<GainObjective> parse_objectives(const std::string& list) {
  if (const std::string problem = objective_list_problem(list); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  std::vector<GainObjective> objectives;
  std::stringstream in(list);
  for (std::string entry; std::getline(in, entry, ',');)
    objectives.push_back(objective_from_name(entry));
  return objectives;
}

std::string objective_column(GainObjective o) {
  switch (o) {
    case GainObjective::kTracking:
      return "rms_position_error_m";
    case GainObjective::kHeading:
      return "rms_yaw_error_rad";
    case GainObjective::kSaturation:
      return "saturation_fraction";
    case GainObjective::kChattering:
      return "chattering";
    case GainObjective::kWorstTracking:
      return "worst_rms_position_error_m";
    case GainObjective::kCvarTracking:
      return "cvar_rms_position_error_m";
  }
  return "unknown";
}

double worst_tracking(std::span<const RolloutResult> flights) {
  return tracking_errors_descending(flights).front();
}

double cvar_tracking(std::span<const RolloutResult> flights, double cvar_alpha) {
  const std::vector<double> errors = tracking_errors_descending(flights);
  const int n = cvar_count(cvar_alpha, static_cast<int>(errors.size()));
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += errors[k];
  return sum / n;
}

double objective_value(GainObjective o, const Evaluation& e, double worst_tracking_m,
                       double cvar_tracking_m) {
  switch (o) {
    case GainObjective::kTracking:
      return e.metrics.rms_position_error_m;
    case GainObjective::kHeading:
      return e.metrics.rms_yaw_error_rad;
    case GainObjective::kSaturation:
      return e.metrics.saturation_fraction;
    case GainObjective::kChattering:
      return e.metrics.chattering_rad_s2;
    case GainObjective::kWorstTracking:
      return worst_tracking_m;
    case GainObjective::kCvarTracking:
      return cvar_tracking_m;
  }
  return 0.0;
}

double scaled_objective(GainObjective o, double value, const CostWeights& w) {
  double scale = 1.0;
  switch (o) {
    case GainObjective::kTracking:
    case GainObjective::kWorstTracking:
    case GainObjective::kCvarTracking:
      scale = w.tracking_scale_m;
      break;
    case GainObjective::kHeading:
      scale = w.heading_scale_rad;
      break;
    case GainObjective::kSaturation:
      scale = w.saturation_scale;
      break;
    case GainObjective::kChattering:
      scale = w.chattering_scale_rad_s2;
      break;
  }
  const double scaled = value / scale;
  // A NaN from a broken flight counts as the worst, as the cost counts it.
  if (!(scaled >= 0.0)) return scaled < 0.0 ? 0.0 : kTermCap;
  return std::min(scaled, kTermCap);
}

Feasibility feasibility(const Evaluation& e) {
  if (e.terms.failure > 0.0) return Feasibility::kFailed;
  if (e.terms.constraint > 0.0) return Feasibility::kViolating;
  return Feasibility::kFeasible;
}

const char* to_string(Feasibility f) {
  switch (f) {
    case Feasibility::kFeasible:
      return "feasible";
    case Feasibility::kViolating:
      return "violating";
    case Feasibility::kFailed:
      return "failed";
  }
  return "unknown";
}

std::vector<double> penalised_fitness(const std::vector<GainObjective>& objectives,
                                      const std::vector<double>& values, const Evaluation& e,
                                      const CostWeights& weights) {
  std::vector<double> f(objectives.size());
  if (feasibility(e) != Feasibility::kFeasible) {
    std::fill(f.begin(), f.end(), e.terms.constraint + e.terms.failure);
    return f;
  }
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    f[i] = scaled_objective(objectives[i], values[i], weights);
  }
  return f;
}

}  // namespace quadtune
