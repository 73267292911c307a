// The grid of a sweep: what each --vary axis sets, its values, and the Cartesian product.
//
// An axis is one of
//   NAME=lo:hi:n      n values from lo to hi, evenly spaced (geometrically with --log NAME)
//   NAME=v1,v2,...    the listed values, in that order
//   NAME=v            one value
//   A+B=...           the same values set on several variables at once (b2+b3=0.1:10:9 keeps
//                     roll and pitch tied)
// where NAME is a gain (kp ... b4), an extra gain of a law (alpha1 ... of super-twisting, which
// every point must then fly), a plant mismatch, a disturbance or a simulation option (see
// sweep_variables()), or one of two categorical axes:
//   gains=published,public_95_6,tuned=runs/tune/best_gains.ini
//                     whole gain sets: a public set's name, a gains file, or LABEL=FILE
//   plant=design,crazys,crazyflie,true=plant.ini
//                     whole plants: a preset's name (crazys, design, crazyflie,
//                     crazys-multibody), a plant file, or LABEL=FILE; each replaces the plant's
//                     dynamics and parameters (not the controller's model, --model-file)
//   trajectory=handout,step:dx=1:duration=4,fast=handout:time-scale=0.5
//                     whole trajectories: a spec (core/trajectory_spec.h), or LABEL=SPEC (an
//                     item is labelled where an '=' comes before any ':'); the time-scale
//                     variable (--time-scale, or an axis of its own) scales each
// The product is ordered like nested loops: the first --vary is the outermost, the last one
// changes fastest. A point's base is the flight the other options describe; the gains axis
// replaces all 14 gains first, then every numeric axis sets its variables.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "io/plant_file.h"
#include "core/gains.h"
#include "sim/rollout.h"

namespace quadtune {

// What one point of a sweep flies, before the scenario set perturbs it.
struct SweepPoint {
  Gains gains;
  Scenario scenario;
  SimulationOptions options;
  // The plant of a plant axis (owned by the grid), or null: the flight's plant.
  const PlantDescription* plant = nullptr;
  // The trajectory of a trajectory axis before the time scale (owned by the grid), or null: the
  // flight's (SweepSettings::common.trajectory).
  const QuinticTrajectory* trajectory = nullptr;
  // Multiplies every waypoint time of the point's trajectory (--time-scale, a time-scale axis).
  double time_scale = 1.0;
};

// A numeric variable an axis can set.
struct SweepVariable {
  const char* name;  // As the option is called: "kd", "mass-scale", "control-rate", ...
  std::string what;
  bool whole;        // Takes whole numbers only (control-delay).
  bool crazys_only;  // Has no effect on the design plant (wind, gusts, motor lag).
  void (*set)(SweepPoint& point, double value);
  // An extra gain of one law (`controller`), which only a point flying that law may set; null
  // for the variables every law has.
  const ExtraGainSpec* extra_gain = nullptr;
  ControllerKind controller = ControllerKind::kSeed;
};

// Every numeric variable: the 14 gains, every law's extra gains, then the flight options.
const std::vector<SweepVariable>& sweep_variables();
// The variable called `name`, or null.
const SweepVariable* find_sweep_variable(const std::string& name);

inline constexpr std::size_t kMaxAxisValues = 10000;

struct SweepAxis {
  enum class Kind { kNumber, kGains, kPlant, kTrajectory };
  Kind kind = Kind::kNumber;
  std::string spec;                             // As given on the command line.
  std::string column;  // CSV column: "kd", "b2+b3", "gains", "plant", "trajectory".
  std::vector<const SweepVariable*> variables;  // kNumber: what it sets (one or tied several).
  bool log = false;
  std::vector<double> values;            // kNumber.
  std::vector<std::string> labels;       // Each value as the CSV writes it.
  std::vector<Gains> gain_sets;          // kGains.
  std::vector<PlantDescription> plants;  // kPlant.
  std::vector<QuinticTrajectory> trajectories;  // kTrajectory.

  std::size_t size() const { return labels.size(); }
  void apply(std::size_t value_index, SweepPoint& point) const;
};

// Parses one --vary spec; `log` spaces a lo:hi:n range geometrically. Throws UsageError with a
// one-line message naming the spec: unknown name (with the nearest one), lo > hi, n < 1, n above
// kMaxAxisValues, a non-finite or malformed number, --log with lo <= 0 or on a list, a fraction
// for a whole-number variable, an unknown gain set or plant, a bad trajectory spec.
SweepAxis parse_axis(const std::string& spec, bool log);
// The gain sets of a gains axis alone ("published,public_95_6,tuned=FILE.ini": labels and gains),
// for another option that takes such a list; UsageError messages name `option`.
SweepAxis parse_gain_set_list(const std::string& text, const char* option);

class SweepGrid {
 public:
  SweepGrid() = default;
  // `vary` in order (first outermost); `log_names` name axes (by column or by any variable the
  // axis sets) to space geometrically. Throws UsageError: a variable on two axes, a --log name
  // that no axis varies, no axis at all.
  SweepGrid(const std::vector<std::string>& vary, const std::vector<std::string>& log_names);
  // A grid of axes built by the caller (tune's validation: its best gains against the published).
  explicit SweepGrid(std::vector<SweepAxis> axes) : axes_(std::move(axes)) {}

  const std::vector<SweepAxis>& axes() const { return axes_; }
  // The number of points, the product of the axis sizes (saturates at SIZE_MAX).
  std::size_t size() const;
  // Value index on each axis of point `index` (row-major: the last axis changes fastest).
  std::vector<std::size_t> coordinates(std::size_t index) const;
  // `base` with point `index`'s values set.
  SweepPoint point(std::size_t index, const SweepPoint& base) const;
  bool varies_gains() const;  // Has a gains axis.
  // The law whose extra gains an axis sets (the first such axis'), or null if none does.
  std::optional<ControllerKind> varied_controller() const;
  bool varies(const std::string& variable) const;

 private:
  std::vector<SweepAxis> axes_;
};

}  // namespace quadtune
