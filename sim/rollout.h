// One flight: a plant, the seed's controller on it, a trajectory, disturbances; a status and
// metrics out. Deterministic: the same inputs and seed give bit-identical results.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/disturbances.h"
#include "sim/metrics.h"
#include "sim/plant_params.h"
#include "sim/trace.h"

namespace quadtune {

enum class PlantKind { kDesign, kCrazyS };
std::string_view to_string(PlantKind kind);

// When a flight counts as failed; checked at every control instant on the true state.
struct FailureLimits {
  double max_position_error_m = 2.0;         // 3-D distance from the reference.
  double max_tilt_rad = 1.3962634015954636;  // 80 degrees between body z and world z.
  double max_impact_speed_m_s = 1.0;       // Touchdown faster than this is a crash (CrazyS plant).
  double max_touchdown_height_m = 0.1;     // Touchdown with the reference higher: landed.
  double max_all_rotors_at_limit_s = 1.0;  // All four commands clamped this long: runaway.
};

struct SimulationOptions {
  double plant_step_s = 1e-3;  // RK4 step.
  double control_rate_hz =
      1000.0;           // Zero-order hold between updates; period a multiple of the step.
  double hold_s = 5.0;  // Flown after the last waypoint.
  // The commanded-tilt limits the metrics grade against (Metrics::commanded_tilt_*), which the
  // tuner's cost treats as constraints: the outer loop's tilt command may exceed the limit in at
  // most 0.5 % of control steps (so its 99th percentile is within it) and the peak in none.
  // 40 deg: the thrust-to-weight ratio of 1.33 at full rotor speed holds altitude only up to
  // acos(1 / 1.33) = 41 deg of tilt, with nothing left for attitude control, so a command beyond
  // it asks for what the vehicle cannot do. (The published set commands at most 39.3 deg on the
  // default flight, and up to 42 deg with sensor noise.) 60 deg: at
  // full thrust the vehicle then falls at a third of g.
  double max_commanded_tilt_rad = 0.6981317007977318;       // 40 deg.
  double max_commanded_tilt_peak_rad = 1.0471975511965976;  // 60 deg.
  // The heading limit the metrics grade against (Metrics::yaw_error_*), which the cost treats
  // as a constraint like the commanded tilt's: |psi - psi_d| above it in at most 0.5 % of the
  // control steps. pi (the default) never binds.
  double max_heading_error_rad = 3.141592653589793;
  FailureLimits limits;
};

// Throws std::invalid_argument naming the option: positive finite values, a plant step no longer
// than the control period and dividing it into a whole number of steps.
void validate(const SimulationOptions& options);

// What the rollout flies: which plant, how it differs from the controller's model, what
// disturbs it, and the seed of its random streams.
struct Scenario {
  PlantKind plant = PlantKind::kCrazyS;
  PlantMismatch mismatch;
  Disturbances disturbances;
  std::uint64_t seed = 0;
};

enum class RolloutStatus { kOk, kDiverged, kNonFinite };
// kLanded: the vehicle came down (slowly enough not to crash) while the reference was in the air,
// or sat on the ground for over a second with the reference in the air (it never took off);
// sitting on the ground is not flying the trajectory, however small the position error.
enum class FailureReason {
  kNone,
  kPositionError,
  kTilt,
  kGroundImpact,
  kLanded,
  kRotorRunaway,
  kNonFinite
};
std::string_view to_string(RolloutStatus status);
std::string_view to_string(FailureReason reason);
struct RolloutResult {
  RolloutStatus status = RolloutStatus::kOk;
  FailureReason reason = FailureReason::kNone;
  double failure_time_s = 0.0;     // When the failure was detected (0 when ok).
  double failure_value = 0.0;      // The offending quantity (m, rad, m/s or s).
  double flight_duration_s = 0.0;  // What was planned: trajectory end + hold.
  Metrics metrics;                 // Over the part that was flown.
};

struct RolloutInputs {
  const VehicleParams& model;  // The controller's model; the plant's preset before mismatch.
  const Gains& gains;
  const QuinticTrajectory& trajectory;
  const Scenario& scenario;
  const SimulationOptions& options;
  CrazySExtras crazys = {};  // CrazyS-only plant constants.
  // The plant's vehicle before mismatch, when it is not the controller's model (a plant preset
  // or file: io/plant_file.h); the mismatch scales it.
  std::optional<VehicleParams> plant_vehicle = std::nullopt;

  const VehicleParams& plant_preset() const { return plant_vehicle ? *plant_vehicle : model; }
};

// A sentence for people, e.g. "diverged at t = 12.3 s: position error 2.01 m over the limit".
std::string describe(const RolloutResult& result, const FailureLimits& limits);

// Flies once. Inputs must be valid (validate() them first); a trace sink, when given, receives
// one row per control step.
RolloutResult fly(const RolloutInputs& inputs, TraceSink* trace = nullptr);

// Rollouts flown together in lanes (SIMD across rollouts) when neighbours share the controller
// model, trajectory, options, CrazyS constants and plant kind (equal values); each result is
// bit-identical to fly() of the same inputs. results[i] belongs to inputs[i].
// A batch fills one vector register: eight lanes with AVX-512 (x86-64-v4), four with AVX2 (eight
// lanes there would not fit the sixteen registers).
//
// kBatchWidth is the width for the instruction set this file is compiled for, a size for the
// caller's arrays; batch_width() is the one the library was built with. No type here depends on
// either and fly_batch takes any count, so a program compiled for another level than the
// library (AVX2 against an AVX-512 build, say) gets the same results: only groups of the
// library's width are flown fastest, so a caller grouping flights should use batch_width().
// A group of at most kNarrowBatchWidth flights flies in vectors of that width (half a register
// on AVX-512), in less time than the same group padded to eight lanes. This is for a batch cut into narrow groups to keep more
// workers busy (tuner/flight_runner.h); it gives the same bits, as four lanes do on AVX2.
#if defined(__AVX512F__)
inline constexpr std::size_t kBatchWidth = 8;
inline constexpr std::size_t kNarrowBatchWidth = 4;
#else
inline constexpr std::size_t kBatchWidth = 4;
inline constexpr std::size_t kNarrowBatchWidth = 4;
#endif
std::size_t batch_width();
void fly_batch(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results);

}  // namespace quadtune
