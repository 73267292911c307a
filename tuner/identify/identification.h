// System identification of the rigid-body plant from a recorded flight, with Ceres.
//
// Method: prediction error over short windows. From the recorded state at a window's first
// sample, the plant (tuner/identify/rigid_body_prediction.h, differentiated by Ceres' Jets)
// predicts the state `horizon` samples later, driven by the recorded rotor speeds, or by the
// recorded rotor commands through the motor lag from the recorded speed at the window's start
// when commands are there; the residual is the prediction minus the record (position, velocity,
// attitude, body rates, rotor speeds), each over its noise level. Why this and not multiple
// shooting: the record has the full state at every sample, so every window can start from a
// measured state and there are no shooting nodes to fit (a 70 s flight would add 3500 x 17 of
// them); why not one step: at 1 kHz a step's change of velocity is far below the sensor noise,
// while over a 20-step window the signal grows with the window and the noise does not.
// Windows are independent residual blocks, so a robust loss (Huber) down-weights the few a
// glitch spoils. Windows that touch the ground (within `min_height_m` of the lowest sample) are
// left out: the prediction has no ground contact.
//
// The report: the fitted values, their standard deviations from Ceres' covariance (scaled by the
// residuals' variance, so that they hold for noise levels other than the assumed ones), the
// residual RMS per state in physical units, and which fitted parameters the flight cannot
// identify (directions of the Jacobian, its columns normalised, with a relative singular value
// below 1e-6: e.g. mass together with the thrust coefficient, since only kF / m moves the
// vehicle; a hover cannot identify the rotor drag).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "sim/plant_params.h"
#include "tuner/identify/flight_record.h"
#include "tuner/identify/rigid_body_prediction.h"

namespace quadtune {

enum class IdentifyLoss { kHuber, kCauchy, kNone };

struct IdentifyOptions {
  std::vector<identify::PlantParameter> fit;  // At least one.
  int horizon = 20;                           // Samples per prediction window.
  int stride = 0;  // Samples between window starts; 0: the horizon (windows do not overlap).
  double max_step_s = 1e-3;    // RK4 steps at most this long (longer intervals are split).
  double min_height_m = 0.01;  // Windows below this above the lowest sample are on the ground.
  // Noise levels: the residuals' scales (the tune's sensor noise, and 1 rad/s on rotor speeds).
  double sigma_position_m = 5e-4;
  double sigma_velocity_m_s = 5e-3;
  double sigma_attitude_rad = 1e-3;
  double sigma_rate_rad_s = 5e-3;
  double sigma_rotor_speed_rad_s = 1.0;
  IdentifyLoss loss = IdentifyLoss::kHuber;
  double loss_scale = 10.0;  // Where the loss leaves the quadratic, in noise levels (block norm).
  int max_iterations = 100;
};

// "mass,inertia,motor-time-constant,drag" -> parameters. Names are the plant file's keys of the
// fittable parameters, and the groups inertia (xx, yy, zz), motor-time-constant (up, down),
// drag (rotor-drag-coefficient) and rolling-moment; throws std::invalid_argument.
std::vector<identify::PlantParameter> parse_fit_list(const std::string& text);
// The plant file key of a parameter.
const char* parameter_key(identify::PlantParameter p);

struct FittedParameter {
  identify::PlantParameter parameter;
  std::string key;
  double start = 0.0;
  double value = 0.0;
  double std_dev = 0.0;  // NaN when Ceres' covariance could not be computed.
  bool identifiable = true;
};

struct IdentifyReport {
  PlantParams plant;  // The start plant with the fitted values.
  std::vector<FittedParameter> parameters;
  // One sentence per direction the flight cannot identify, naming the parameters in it.
  std::vector<std::string> unidentifiable;
  static constexpr int kStates = 16;
  static const std::array<const char*, kStates>& state_names();  // x_m ... w4_rad_s
  std::array<double, kStates> residual_rms{};  // Physical units; rotor speeds NaN without commands.
  int windows = 0;
  int samples = 0;
  int skipped_windows = 0;  // On the ground.
  bool used_commands = false;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;  // Ceres' termination type and message.
  bool converged = false;
  bool covariance_ok = false;
};

// Fits `options.fit` of `start` to `record`. Throws std::invalid_argument for a record that
// cannot identify them: too short (fewer usable windows than needed), no commands when the motor
// lag is fitted, a plant start point that is not valid.
IdentifyReport identify_plant(const FlightRecord& record, const PlantParams& start,
                              const IdentifyOptions& options);

}  // namespace quadtune
