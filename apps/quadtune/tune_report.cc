#include "apps/quadtune/tune_report.h"

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "io/columns.h"
#include "io/json.h"

namespace quadtune {

namespace {

// One table: a row per physical figure, the tuned and the published set side by side. Each value
// column is as wide as its widest cell and at least kValueWidth, and two spaces at least part the
// columns, so that no figure runs into the next however large it is.
std::string comparison(const std::string& title, const Metrics& best, const Metrics& published,
                       const std::string& best_status, const std::string& published_status) {
  constexpr std::size_t kNameWidth = 26;
  constexpr std::size_t kValueWidth = 16;
  constexpr std::size_t kGap = 2;
  struct Row {
    std::string name, a, b;
  };
  std::vector<Row> rows = {{"", "tuned", "published"}};
  auto row = [&rows](const char* name, const std::string& a, const std::string& b) {
    rows.push_back({name, a, b});
  };
  auto mm = [](double m) { return fmt::format("{:.1f} mm", 1e3 * m); };
  auto percent = [](double f) { return fmt::format("{:.1f} %", 100.0 * f); };
  row("status", best_status, published_status);
  row("RMS position error", mm(best.rms_position_error_m), mm(published.rms_position_error_m));
  row("  x / y / z",
      fmt::format("{:.1f}/{:.1f}/{:.1f}", 1e3 * best.rms_axis_error_m.x(),
                  1e3 * best.rms_axis_error_m.y(), 1e3 * best.rms_axis_error_m.z()),
      fmt::format("{:.1f}/{:.1f}/{:.1f}", 1e3 * published.rms_axis_error_m.x(),
                  1e3 * published.rms_axis_error_m.y(), 1e3 * published.rms_axis_error_m.z()));
  row("RMS yaw error", fmt::format("{:.3f} rad", best.rms_yaw_error_rad),
      fmt::format("{:.3f} rad", published.rms_yaw_error_rad));
  row("  max yaw error", fmt::format("{:.1f} deg", best.max_yaw_error_rad * 57.29577951308232),
      fmt::format("{:.1f} deg", published.max_yaw_error_rad * 57.29577951308232));
  row("saturation", percent(best.saturation_fraction), percent(published.saturation_fraction));
  row("chattering (rad/s^2)", fmt::format("{:.4g}", best.chattering_rad_s2),
      fmt::format("{:.4g}", published.chattering_rad_s2));
  row("commanded tilt p99/max",
      fmt::format("{:.1f}/{:.1f} deg", best.commanded_tilt_p99_deg, best.commanded_tilt_max_deg),
      fmt::format("{:.1f}/{:.1f} deg", published.commanded_tilt_p99_deg,
                  published.commanded_tilt_max_deg));
  row("  steps above limit/peak",
      fmt::format("{:.2f}/{:.2f} %", 100 * best.commanded_tilt_over_limit_fraction,
                  100 * best.commanded_tilt_over_peak_fraction),
      fmt::format("{:.2f}/{:.2f} %", 100 * published.commanded_tilt_over_limit_fraction,
                  100 * published.commanded_tilt_over_peak_fraction));
  std::size_t width_a = kValueWidth, width_b = kValueWidth;
  for (const Row& r : rows) {
    width_a = std::max(width_a, r.a.size() + kGap);
    width_b = std::max(width_b, r.b.size() + kGap);
  }
  std::string t = title + "\n";
  for (const Row& r : rows) {
    t += fmt::format("  {:<{}}{:>{}}{:>{}}\n", r.name, kNameWidth, r.a, width_a, r.b, width_b);
  }
  return t;
}

std::string flights_of(const Evaluation& e, int scenarios) {
  if (e.failed_flights > 0) return fmt::format("{} of {} failed", e.failed_flights, scenarios);
  if (e.violating_flights > 0) {
    return fmt::format("{} of {} violate", e.violating_flights, scenarios);
  }
  return fmt::format("{} flown", scenarios);
}

}  // namespace

std::string tune_report(const Evaluation& best, const Evaluation& published, int training_scenarios,
                        const Validation* v, const std::string& nominal) {
  std::string out;
  if (v != nullptr) {
    for (int k = 0; k < v->scenarios; ++k) {
      // The nominal plant and it with sensor noise only; the held-out plants, trajectories and
      // wide plants are the verdict's line.
      const ScenarioKind kind = v->kind(k);
      const bool noisy = kind == ScenarioKind::kNominalWithSensorNoise;
      if (kind != ScenarioKind::kNominal && !noisy) continue;  // The held-out cases: the verdict.
      const SweepRow &b = v->best(k), &p = v->published(k);
      out += comparison(fmt::format("the nominal plant, {}{}:", nominal,
                                    noisy ? ", with a Crazyflie's sensor noise" : ""),
                        b.metrics, p.metrics, std::string(to_string(b.status)),
                        std::string(to_string(p.status)));
    }
  }
  out +=
      comparison(fmt::format("the {} training plant{} (mean over the flights the cost combines):",
                             training_scenarios, training_scenarios > 1 ? "s" : ""),
                 best.metrics, published.metrics, flights_of(best, training_scenarios),
                 flights_of(published, training_scenarios));
  if (v != nullptr) out += "validation: " + validation_verdict(v->summary) + "\n";
  return out;
}

std::string evaluation_json(const Evaluation& e) {
  // Every metric of the evaluation (the mean over its flights), under the names of every table.
  Metrics m = e.metrics;  // The column accessors take a mutable value.
  JsonObject metrics;
  for (const MetricColumn& c : metric_columns()) metrics.add(c.name, c.field(m));
  JsonObject o;
  o.add(kCostColumn, e.cost);
  for (const CostTermColumn& c : cost_term_columns()) o.add(c.name, e.terms.*c.term);
  o.add(kNominalExcessColumn, e.nominal_excess)
      .add("failed_flights", e.failed_flights)
      .add("violating_flights", e.violating_flights)
      .add_raw("metrics", metrics.str(false));
  return o.str(false);
}

}  // namespace quadtune
