#include "apps/quadtune/pareto_outputs.h"

#include <charconv>
#include <stdexcept>

#include <fmt/format.h>

#include "io/tune_outputs.h"

namespace quadtune {

namespace {

constexpr const char* kValidationColumns =
    "validation_plants,validation_flown,validation_rms_median_m,validation_saturation_median,"
    "validation_chattering_median,validation_commanded_tilt_p99_max_deg,"
    "validation_lower_rms_share,validation_verdict";
constexpr std::size_t kValidationColumnCount = 8;
// index, generation, feasibility; then the fitness; then the two robustness figures.
constexpr std::size_t kLeadingColumns = 3;
constexpr std::size_t kRobustnessColumns = 2;

bool parse_double(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && ptr == end;
}

std::size_t evaluation_field_count() {
  std::size_t n = 1;
  for (const char c : evaluation_header()) n += c == ',';
  return n;
}

}  // namespace

std::string pareto_header_row(const std::vector<GainObjective>& objectives, bool front,
                              ControllerKind controller) {
  std::string row = "index,generation,feasibility";
  for (const GainObjective o : objectives) row += fmt::format(",fitness_{}", to_string(o));
  row += ",worst_rms_position_error_m,cvar_rms_position_error_m,";
  row += evaluation_header() + "," + gains_header(controller);
  if (front) row += fmt::format(",{}", kValidationColumns);
  return row + "\n";
}

std::string pareto_row(const ParetoRecord& r, const ValidationSummary* v, bool front) {
  const GainPoint& p = r.point;
  std::string row =
      fmt::format("{},{},{}", p.index, r.generation, to_string(feasibility(p.evaluation)));
  for (const double f : p.fitness) row += fmt::format(",{}", f);
  row += fmt::format(",{},{},{},{}", p.worst_tracking_m, p.cvar_tracking_m,
                     evaluation_fields(p.evaluation), gains_fields(p.evaluation.gains));
  if (front) {
    if (v != nullptr) {
      row += fmt::format(",{},{},{},{},{},{},{},{}", v->plants, v->flown_best, v->rms_best_median_m,
                         v->saturation_best_median, v->chattering_best_median,
                         v->commanded_tilt_p99_best_max_deg, v->dominates_share,
                         to_string(v->verdict));
    } else {
      row += std::string(kValidationColumnCount, ',');
    }
  }
  return row + "\n";
}

ParetoLog read_pareto_log(const std::string& path, const std::vector<GainObjective>& objectives,
                          const CostWeights& weights, const Gains& start) {
  // Every row flies the start gains' law and structure (read_history's rule).
  const ControllerKind controller = start.controller;
  const std::size_t m = objectives.size();
  const std::size_t evaluation_fields = evaluation_field_count();
  const std::size_t columns =
      kLeadingColumns + m + kRobustnessColumns + evaluation_fields + gain_names(controller).size();
  CsvLog csv = read_csv_log(path, pareto_header_row(objectives, false, controller), columns,
                            "a pareto all.csv with these objectives");
  ParetoLog log;
  log.comments = std::move(csv.comments);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::vector<std::string>& f = csv.rows[r];
    ParetoRecord record;
    GainPoint& p = record.point;
    p.index = static_cast<long>(r);
    p.evaluation.gains.controller = controller;
    p.evaluation.gains.structure = start.structure;
    bool ok = std::from_chars(f[1].data(), f[1].data() + f[1].size(), record.generation).ec ==
              std::errc();
    p.fitness.resize(m);
    for (std::size_t i = 0; ok && i < m; ++i)
      ok = parse_double(f[kLeadingColumns + i], p.fitness[i]);
    const std::size_t robust = kLeadingColumns + m;
    ok = ok && parse_double(f[robust], p.worst_tracking_m) &&
         parse_double(f[robust + 1], p.cvar_tracking_m) &&
         parse_evaluation_fields(f, robust + kRobustnessColumns, p.evaluation) &&
         parse_gains_fields(f, robust + kRobustnessColumns + evaluation_fields, p.evaluation.gains);
    if (!ok) {
      throw std::runtime_error(
          fmt::format("{} line {}: a field is not a number", path, csv.lines[r]));
    }
    for (const GainObjective o : objectives) {
      p.values.push_back(objective_value(o, p.evaluation, p.worst_tracking_m, p.cvar_tracking_m));
    }
    // The fitness follows from the rest: a row that disagrees was not written by this code.
    if (penalised_fitness(objectives, p.values, p.evaluation, weights) != p.fitness ||
        f[2] != to_string(feasibility(p.evaluation))) {
      throw std::runtime_error(fmt::format(
          "{} line {}: the fitness does not follow from the row's metrics with these options", path,
          csv.lines[r]));
    }
    log.rows.push_back(std::move(record));
  }
  return log;
}

}  // namespace quadtune
