#include "sweep/tune_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/cost_options.h"
#include "io/flight_options.h"
#include "io/json.h"
#include "io/scenario_options.h"

namespace quadtune {

namespace {

// The share of the plants both sets fly on which the best tracks better, for "better": the
// tune's own promise; below kWorseShare it tracks worse on most of them.
constexpr double kBetterShare = 0.8;
constexpr double kWorseShare = 0.5;

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

bool flew(const SweepRow& row) { return row.status == RolloutStatus::kOk; }
bool violated(const SweepRow& row) { return flew(row) && row.cost.constraint > 0.0; }

void count(CaseGroupSummary& g, const SweepRow& b, const SweepRow& p) {
  ++g.cases;
  g.flown_best += flew(b);
  g.flown_published += flew(p);
  if (flew(b) && flew(p)) {
    ++g.both_flown;
    g.best_lower_rms += b.metrics.rms_position_error_m < p.metrics.rms_position_error_m;
  }
}

// "12 tilt, 4 ground_impact": how the failed rows of `rows` (one set's held-out cases) ended,
// each reason with its count in FailureReason order.
std::string failure_counts(const std::vector<const SweepRow*>& rows) {
  std::vector<int> counts;
  for (const SweepRow* r : rows) {
    if (flew(*r)) continue;
    const auto reason = static_cast<std::size_t>(r->reason);
    if (counts.size() <= reason) counts.resize(reason + 1, 0);
    ++counts[reason];
  }
  std::string text;
  for (std::size_t reason = 0; reason < counts.size(); ++reason) {
    if (counts[reason] == 0) continue;
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", counts[reason],
                        to_string(static_cast<FailureReason>(reason)));
  }
  return text;
}

// `best` and `published`: a set's rows on the validation scenarios, in scenario order.
ValidationSummary summarise(const SweepRow* best, const SweepRow* published, int scenarios) {
  ValidationSummary s;
  std::vector<double> rms_best, rms_published, ratio, sat_best, sat_published, chat_best,
      chat_published;
  std::vector<const SweepRow*> held_out_best, held_out_published;
  for (int k = 0; k < scenarios; ++k) {
    const SweepRow &b = best[k], &p = published[k];
    const ScenarioKind kind = b.scenario_kind;
    if (kind == ScenarioKind::kNominal || kind == ScenarioKind::kNominalWithSensorNoise) continue;
    held_out_best.push_back(&b);
    held_out_published.push_back(&p);
    if (flew(p) && !flew(b)) s.lost.push_back(validation_case_name(b));
    if (kind == ScenarioKind::kHeldOutTrajectory) count(s.trajectories, b, p);
    if (kind == ScenarioKind::kWidePlant) count(s.wide_plants, b, p);
    if (kind != ScenarioKind::kPerturbed) continue;
    ++s.plants;
    if (flew(b)) {
      ++s.flown_best;
      rms_best.push_back(b.metrics.rms_position_error_m);
      sat_best.push_back(b.metrics.saturation_fraction);
      chat_best.push_back(b.metrics.chattering_rad_s2);
      s.commanded_tilt_p99_best_max_deg =
          std::max(s.commanded_tilt_p99_best_max_deg, b.metrics.commanded_tilt_p99_deg);
    }
    if (flew(p)) {
      ++s.flown_published;
      rms_published.push_back(p.metrics.rms_position_error_m);
      sat_published.push_back(p.metrics.saturation_fraction);
      chat_published.push_back(p.metrics.chattering_rad_s2);
    }
    s.violating_best += violated(b);
    s.violating_published += violated(p);
    if (flew(b) && flew(p)) {
      ++s.both_flown;
      s.best_lower_rms += b.metrics.rms_position_error_m < p.metrics.rms_position_error_m;
      ratio.push_back(b.metrics.rms_position_error_m / p.metrics.rms_position_error_m);
    }
  }
  s.dominates_share = s.both_flown > 0 ? static_cast<double>(s.best_lower_rms) / s.both_flown
                                       : std::numeric_limits<double>::quiet_NaN();
  s.rms_best_median_m = median(rms_best);
  s.rms_published_median_m = median(rms_published);
  s.rms_ratio_median = median(ratio);
  s.saturation_best_median = median(sat_best);
  s.saturation_published_median = median(sat_published);
  s.chattering_best_median = median(chat_best);
  s.chattering_published_median = median(chat_published);
  // Every held-out case together: plants, trajectories and wide plants.
  CaseGroupSummary all;
  all.flown_best = s.flown_best + s.trajectories.flown_best + s.wide_plants.flown_best;
  all.flown_published =
      s.flown_published + s.trajectories.flown_published + s.wide_plants.flown_published;
  all.both_flown = s.both_flown + s.trajectories.both_flown + s.wide_plants.both_flown;
  all.best_lower_rms =
      s.best_lower_rms + s.trajectories.best_lower_rms + s.wide_plants.best_lower_rms;
  // Nothing flown by both: the flights decide alone.
  const double share =
      all.both_flown > 0 ? static_cast<double>(all.best_lower_rms) / all.both_flown : 1.0;
  // Better needs every case the published set flies flown too (survival first), some case
  // flown, and no more plants flown outside the constraints, so a tune cannot buy held-out
  // tracking with commands it was kept from on its training plants.
  s.failures_best = failure_counts(held_out_best);
  s.failures_published = failure_counts(held_out_published);
  if (!held_out_best.empty() && all.flown_best == 0 && all.flown_published == 0) {
    s.verdict = ValidationSummary::Verdict::kNoneFlown;
  } else if (all.flown_best < all.flown_published || share < kWorseShare) {
    s.verdict = ValidationSummary::Verdict::kWorse;
  } else if (s.lost.empty() && all.flown_best > 0 && share >= kBetterShare &&
             s.violating_best <= s.violating_published) {
    s.verdict = ValidationSummary::Verdict::kBetter;
  } else {
    s.verdict = ValidationSummary::Verdict::kMixed;
  }
  return s;
}

std::string group_json(const CaseGroupSummary& g) {
  JsonObject o;
  o.add("cases", g.cases)
      .add("flown_best", g.flown_best)
      .add("flown_published", g.flown_published)
      .add("both_flown", g.both_flown)
      .add("best_lower_rms", g.best_lower_rms);
  return o.str(false);
}

std::string flight_json(const SweepRow& r) {
  const Metrics& m = r.metrics;
  JsonObject o;
  o.add("status", to_string(r.status))
      .add("rms_position_error_m", m.rms_position_error_m)
      .add("rms_error_z_m", m.rms_axis_error_m.z())
      .add("saturation_fraction", m.saturation_fraction)
      .add("chattering", m.chattering_rad_s2)
      .add("commanded_tilt_p99_deg", m.commanded_tilt_p99_deg)
      .add("commanded_tilt_max_deg", m.commanded_tilt_max_deg)
      .add("cost", r.total_cost());
  return o.str(false);
}

}  // namespace

ScenarioKind Validation::kind(int scenario) const { return rows[scenario].scenario_kind; }

std::string validation_case_name(const SweepRow& r) {
  const std::string head = fmt::format("{} {}", to_string(r.scenario_kind), r.scenario_index);
  if (r.scenario_kind == ScenarioKind::kHeldOutTrajectory) {
    return fmt::format("{}: {}", head, r.scenario_trajectory);
  }
  const PlantMismatch& m = r.scenario.mismatch;
  const Disturbances& d = r.scenario.disturbances;
  std::string text = fmt::format(
      "{}: mass x{:.3g}, inertia x{:.3g}, kF x{:.3g}, kM x{:.3g}, motor lag x{:.3g}, delay {}",
      head, m.mass_scale, m.inertia_scale, m.thrust_coefficient_scale, m.moment_coefficient_scale,
      m.motor_time_constant_scale, d.control_delay_steps);
  if (d.wind.mean_m_s.norm() > 0.0)
    text += fmt::format(", wind {:.3g} m/s", d.wind.mean_m_s.norm());
  if (d.wind.gust_intensity_m_s > 0.0) {
    text += fmt::format(", gusts {:.3g} m/s", d.wind.gust_intensity_m_s);
  }
  return text;
}

namespace {

// The sweep of the validation: a gains axis over `sets` (then the published set, last), every
// set on the nominal plant, the nominal plant with sensor noise when there is any, then the
// held-out plants.
SweepSettings validation_sweep(const TuneJob& job, const std::vector<std::string>& labels,
                               const std::vector<Gains>& sets, const std::string& spec,
                               int& scenarios) {
  SweepSettings s;
  SweepAxis gains;
  gains.kind = SweepAxis::Kind::kGains;
  gains.spec = spec;
  gains.column = "gains";
  gains.labels = labels;
  gains.gain_sets = sets;
  gains.labels.push_back("published");
  gains.gain_sets.push_back(published_gains());
  s.grid = SweepGrid(std::vector<SweepAxis>{gains});
  s.base = {job.flight.gains, job.flight.scenario, job.flight.options};
  s.common = {job.flight.model, *job.flight.trajectory, job.flight.crazys,
              job.flight.plant_vehicle};
  s.scenarios = job.scenario_set;
  const int nominal = job.scenario_set.ranges.sensor_noise > 0.0 ? 2 : 1;
  s.scenarios.count = nominal + job.validation_plants;
  scenarios = s.scenarios.total(ScenarioStream::kValidation);
  s.seed = job.settings.seed;
  s.weights = job.problem.weights;
  s.per_scenario = true;
  s.stream = ScenarioStream::kValidation;
  return s;
}

}  // namespace

Validation run_validation(const TuneJob& job, const Gains& best, int threads) {
  Validation v;
  v.settings =
      validation_sweep(job, {"best"}, {best}, "gains=best=best_gains.ini,published", v.scenarios);
  v.rows = fly_sweep(v.settings, threads);
  v.summary = summarise(&v.rows[0], &v.rows[v.scenarios], v.scenarios);
  return v;
}

std::vector<ValidationSummary> validate_gain_sets(const TuneJob& job,
                                                  const std::vector<Gains>& sets, int threads) {
  if (sets.empty()) return {};
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < sets.size(); ++i) labels.push_back(fmt::format("set{}", i));
  int scenarios = 0;
  const SweepSettings settings = validation_sweep(job, labels, sets, "gains", scenarios);
  const std::vector<SweepRow> rows = fly_sweep(settings, threads);
  const SweepRow* published = &rows[sets.size() * scenarios];
  std::vector<ValidationSummary> out;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    out.push_back(summarise(&rows[i * scenarios], published, scenarios));
  }
  return out;
}

std::string validation_csv(const Validation& v, const std::vector<std::string>& comment_lines) {
  return sweep_csv(v.settings, v.rows, comment_lines);
}

std::string validation_config(const po::variables_map& vm, const Validation& v) {
  po::options_description flight;
  flight.add(scenario_set_options()).add(cost_options()).add(flight_options());
  return "# the sweep behind validation.csv: cd into this folder, then\n"
         "#   quadtune sweep --config validation.ini --out check.csv\n" +
         format_config(vm, flight, {"gains", "scenarios"}) +
         fmt::format(
             "scenarios = {}\nscenario-stream = validation\nper-scenario = true\n"
             "vary = {}\n",
             v.settings.scenarios.count, v.settings.grid.axes().front().spec);
}

std::string validation_json(const Validation& v) {
  const ValidationSummary& s = v.summary;
  JsonObject o;
  o.add("plants", s.plants)
      .add("flown_best", s.flown_best)
      .add("flown_published", s.flown_published)
      .add("both_flown", s.both_flown)
      .add("rms_best_median_m", s.rms_best_median_m)
      .add("rms_published_median_m", s.rms_published_median_m)
      .add("rms_ratio_median", s.rms_ratio_median)
      .add("saturation_best_median", s.saturation_best_median)
      .add("saturation_published_median", s.saturation_published_median)
      .add("chattering_best_median", s.chattering_best_median)
      .add("chattering_published_median", s.chattering_published_median)
      .add("commanded_tilt_p99_best_max_deg", s.commanded_tilt_p99_best_max_deg)
      .add("violating_best", s.violating_best)
      .add("violating_published", s.violating_published)
      .add("dominates_share", s.dominates_share)
      .add_raw("trajectories", group_json(s.trajectories))
      .add_raw("wide_plants", group_json(s.wide_plants))
      .add_raw("lost", json_string_array(s.lost))
      .add("failures_best", s.failures_best)
      .add("failures_published", s.failures_published)
      .add("verdict", to_string(s.verdict))
      .add("verdict_text", validation_verdict(s));
  for (int k = 0; k < v.scenarios; ++k) {
    if (v.kind(k) != ScenarioKind::kNominal && v.kind(k) != ScenarioKind::kNominalWithSensorNoise) {
      continue;
    }
    JsonObject pair;
    pair.add_raw("best", flight_json(v.best(k))).add_raw("published", flight_json(v.published(k)));
    o.add_raw(to_string(v.kind(k)), pair.str(false));
  }
  return o.str(false);
}

const char* to_string(ValidationSummary::Verdict verdict) {
  switch (verdict) {
    case ValidationSummary::Verdict::kBetter:
      return "better";
    case ValidationSummary::Verdict::kWorse:
      return "worse";
    case ValidationSummary::Verdict::kNoneFlown:
      return "none_flown";
    case ValidationSummary::Verdict::kMixed:
      break;
  }
  return "mixed";
}

std::string validation_verdict(const ValidationSummary& s) {
  if (s.verdict == ValidationSummary::Verdict::kNoneFlown) {
    const int cases = s.plants + s.trajectories.cases + s.wide_plants.cases;
    return fmt::format(
        "no verdict: neither the tuned nor the published gains fly any of the {} held-out "
        "case(s); how the flights ended: tuned {}, published {} (a plant or model these gains "
        "cannot fly: check --plant-file and --model-file)",
        cases, s.failures_best, s.failures_published);
  }
  if (s.plants == 0) return "no held-out plants (--validation-plants 0)";
  const char* word = s.verdict == ValidationSummary::Verdict::kBetter  ? "better than"
                     : s.verdict == ValidationSummary::Verdict::kWorse ? "WORSE than"
                                                                       : "mixed against";
  std::string text = fmt::format(
      "on {} held-out plants the tuned gains are {} the published set: they fly {} (published "
      "{})",
      s.plants, word, s.flown_best, s.flown_published);
  if (s.both_flown > 0) {
    text += fmt::format(
        ", track better on {} of the {} both fly ({:.0f} %); median RMS {:.1f} mm against {:.1f} "
        "mm, saturation {:.1f} % against {:.1f} %",
        s.best_lower_rms, s.both_flown, 100.0 * s.dominates_share, 1e3 * s.rms_best_median_m,
        1e3 * s.rms_published_median_m, 100.0 * s.saturation_best_median,
        100.0 * s.saturation_published_median);
  }
  text += fmt::format("; they break the commanded-tilt constraint on {} (published {})",
                      s.violating_best, s.violating_published);
  const auto group = [&text](const CaseGroupSummary& g, const char* what) {
    if (g.cases == 0) return;
    text += fmt::format("; on {} {} they fly {} (published {}), track better on {} of {}", g.cases,
                        what, g.flown_best, g.flown_published, g.best_lower_rms, g.both_flown);
  };
  group(s.trajectories, "held-out trajectories");
  group(s.wide_plants, "plants of a wider box");
  if (!s.lost.empty()) {
    text += fmt::format("; they crash on {} case(s) the published set flies: {}", s.lost.size(),
                        fmt::join(s.lost, "; "));
  }
  return text;
}

}  // namespace quadtune
