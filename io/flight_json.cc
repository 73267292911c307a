#include "io/flight_json.h"

#include "core/build_info.h"
#include "io/columns.h"
#include "io/json.h"
#include "io/plant_file.h"

namespace quadtune {

std::string flight_json(const FlightSetup& setup, const RolloutResult& r, const Evaluation& e) {
  JsonObject json;
  json.add("status", to_string(r.status))
      .add("failure_reason", to_string(r.reason))
      .add("failure_time_s", r.failure_time_s)
      .add("description", describe(r, setup.options.limits))
      .add("plant", setup.plant_name)
      .add("dynamics", plant_dynamics_name(setup.scenario.plant))
      .add("gains_source", setup.gains_source)
      .add_raw("gains", gains_json(setup.gains))
      .add("seed", setup.scenario.seed)
      .add("flight_duration_s", r.flight_duration_s);
  Metrics metrics = r.metrics;  // The column accessors take a mutable value.
  for (const MetricColumn& c : metric_columns()) json.add(c.name, c.field(metrics));
  json.add("max_heading_error_deg", setup.options.max_heading_error_rad * 57.29577951308232)
      .add("max_commanded_tilt_deg", setup.options.max_commanded_tilt_rad * 57.29577951308232)
      .add("max_commanded_tilt_peak_deg",
           setup.options.max_commanded_tilt_peak_rad * 57.29577951308232)
      .add(kCostColumn, e.cost);
  for (const CostTermColumn& c : cost_term_columns()) json.add(c.name, e.terms.*c.term);
  json.add(kNominalExcessColumn, e.nominal_excess).add("revision", kGitRevision);
  return json.str();
}

}  // namespace quadtune
