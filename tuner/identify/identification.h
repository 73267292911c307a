// System identification of the rigid-body plant from a recorded flight, with Ceres.
//
// Method: multiple shooting over short windows. The flight is cut into windows of `horizon`
// sample intervals that share no sample; each window's start state (position, velocity,
// attitude, body rates and, when the rotor commands drive the fit, the rotor speeds) is an
// unknown of the fit, a shooting node (tuner/identify/shooting_window.h). A node has a prior
// residual, itself against the record at its sample, and from it the plant
// (tuner/identify/rigid_body_prediction.h, differentiated by Ceres' Jets) predicts every later
// sample of the window, each compared with the record (position, velocity, attitude, body
// rates, rotor speeds), each channel over its noise level. The rotors are driven by the
// recorded commands through the motor lag (from the node's rotor speeds when speeds are
// recorded, from the commands' own history when they are not) or, without commands, by the
// recorded speeds.
//
// Why nodes: starting each window at the *measured* state makes its noise a regressor (errors
// in variables): CrazyS's rotor drag turns a start velocity 5 mm/s off into a moment that the
// fit explains by a wrong inertia (Ixx came out 3.4 times too large that way). A node is
// estimated from all the window's samples, so its error is what the data cannot tell, and the
// parameters' covariance, taken with the nodes (the inverse of the parameters' information once
// the nodes are eliminated, which is the parameters' block of the whole (J'J)^-1), holds their
// uncertainty too. Why windows that are not chained: with no residual holding two nodes
// the nodes form an independent set, so a Schur solver (DENSE_SCHUR) eliminates them window by
// window; a chain of continuity residuals would make the reduced system as large as the
// flight. What the chain would add (the record's information across window boundaries) is one
// interval in `horizon`. Why not one step: at 1 kHz a step's change of velocity is far below
// the sensor noise, while over a 20-step window it grows with the window and the noise does not.
//
// Each window's prediction and each prior is one residual block under a robust loss (Huber), so
// a glitch spoils one window only. Windows that touch the ground (within `min_height_m` of the
// lowest sample) are left out: the prediction has no ground contact. Two solves: the second
// weighs each channel group by the noise level the first one's residuals show.
//
// The report: the fitted values, their standard deviations from that covariance (with the
// measured noise levels), the residual RMS per state in physical units, the noise levels, and
// which fitted parameters the flight cannot identify (directions of the parameters' marginal
// information, the nodes eliminated, with a relative singular value below 1e-6: e.g. mass
// together with the thrust coefficient, since only kF / m moves the vehicle; a hover cannot
// identify the rotor drag).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "sim/plant_params.h"
#include "tuner/identify/flight_record.h"
#include "tuner/identify/rigid_body_prediction.h"

namespace quadtune {

enum class IdentifyLoss { kHuber, kCauchy, kNone };

// Where a fit has got, after each Levenberg-Marquardt iteration: for a progress line.
struct IdentifyProgress {
  int solve = 1;  // Of the two (see identify_plant).
  int iteration = 0;
  int max_iterations = 0;
  double cost = 0.0;
  // The iteration's fall of the cost over the cost before it (0 for a rejected step); the solve
  // has converged once it is below converged_below.
  double relative_decrease = 0.0;
  double converged_below = 0.0;
};

struct IdentifyOptions {
  std::vector<identify::PlantParameter> fit;  // At least one.
  int horizon = 20;                           // Samples per prediction window.
  int stride = 0;  // Samples between window starts; 0: horizon + 1 (windows share no sample).
  double max_step_s = 1e-3;    // RK4 steps at most this long (longer intervals are split).
  double min_height_m = 0.01;  // Windows below this above the lowest sample are on the ground.
  // Assumed noise levels: the first solve's residual scales (the tune's sensor noise, and 1 rad/s
  // on rotor speeds); the second solve's are measured.
  double sigma_position_m = 5e-4;
  double sigma_velocity_m_s = 5e-3;
  double sigma_attitude_rad = 1e-3;
  double sigma_rate_rad_s = 5e-3;
  double sigma_rotor_speed_rad_s = 1.0;
  IdentifyLoss loss = IdentifyLoss::kHuber;
  double loss_scale = 3.0;  // Where the loss leaves the quadratic: a block's RMS in noise levels.
  int max_iterations = 100;
  // A fit estimated to need more memory than this (MB) is refused before it starts: the
  // Jacobians Ceres keeps grow with the windows, by about 26 bytes per residual and column
  // (fitted parameters plus the node's size), some 10 kB per sample at the default horizon and
  // stride, above some 50 MB for the rest.
  double max_memory_mb = 4096.0;
  // Called from the calling thread after each iteration, when set; it changes nothing in the fit.
  // What it throws ends the fit and is thrown by identify_plant.
  std::function<void(const IdentifyProgress&)> progress;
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
  double std_dev = 0.0;  // NaN when a fitted parameter is not identifiable (covariance_ok).
  bool identifiable = true;
};

struct IdentifyReport {
  PlantParams plant;  // The start plant with the fitted values.
  std::vector<FittedParameter> parameters;
  // One sentence per direction the flight cannot identify, naming the parameters in it.
  std::vector<std::string> unidentifiable;
  static constexpr int kStates = 16;
  static const std::array<const char*, kStates>& state_names();  // x_m ... w4_rad_s
  // Physical units; rotor speeds NaN unless both speeds and commands are recorded.
  std::array<double, kStates> residual_rms{};
  // The noise levels the fit weighed by, measured from its residuals: position (m), velocity
  // (m/s), attitude (rad), body rate (rad/s), rotor speed (rad/s; the assumed one unless both
  // speeds and commands are recorded).
  std::array<double, 5> noise_levels{};
  // The noise levels the record shows on its own, by group as noise_levels (rotor speed NaN
  // unless its residuals are fitted): each sample's scatter about the line through its two
  // neighbours, inside the windows, by a median (robust to glitches and to the controller's
  // steps), kept above 1 % of the assumed level as the weights are. A noise-free record shows its
  // rounding and its curvature.
  std::array<double, 5> record_noise_levels{};
  // Each group's residual RMS over record_noise_levels: about 1 when the plant explains the
  // record down to its noise (NaN for a group not fitted).
  std::array<double, 5> residual_to_record_noise{};
  // Why the fitted plant is not the vehicle that flew the record, one sentence each: residuals
  // more than kMismatchRatio times the record's noise, a fitted value outside its physical range
  // or at the fit's bound. Empty when nothing says so. The record's noise is taken for white: a
  // record filtered before it was logged shows less scatter than its errors have, and its fits
  // read as mismatched.
  std::vector<std::string> mismatch;
  // How each window's prediction fares: the RMS of its errors per channel group (as
  // noise_levels: position m, velocity m/s, attitude rad, body rate rad/s, rotor speed rad/s; NaN
  // for a group not fitted), with the start plant flown from the record's state at the window's
  // first sample (before the fit) and with the fitted plant from the fitted start state (its
  // node). The prediction's own samples only, not the node's prior.
  struct WindowError {
    double time_s = 0.0;  // The window's first sample.
    std::array<double, 5> start{}, fitted{};
  };
  std::vector<WindowError> window_errors;
  // Far above the ratio of a plant that explains a record with white noise (about 1).
  static constexpr double kMismatchRatio = 2.0;
  int windows = 0;
  int samples = 0;
  int skipped_windows = 0;          // On the ground.
  int windows_without_history = 0;  // Commands alone: too early for the motor warm-up.
  int node_size = 0;                // Unknowns per window's start state.
  bool used_commands = false;       // The commands drive the rotors (through the motor lag).
  bool used_speeds = false;         // Rotor speeds recorded.
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;  // Ceres' termination type and message.
  bool converged = false;
  bool covariance_ok = false;  // Every fitted parameter identifiable: standard deviations.
};

// The physical ranges a fitted plant must keep, one sentence for each that `plant` leaves (part
// of IdentifyReport::mismatch): no principal inertia above all the mass at twice the arm's length
// from the axis, and a thrust that lifts the vehicle (it flew the record). Only the ranges that a
// parameter of `fitted` enters. Not the triangle inequality of the inertias: the simulated plants
// perturbed axis by axis, the studies' hidden plant among them, break it.
std::vector<std::string> physical_range_problems(
    const PlantParams& plant, const std::vector<identify::PlantParameter>& fitted);

// Fits `options.fit` of `start` to `record`. Throws std::invalid_argument for a record that
// cannot identify them: too short (fewer usable windows than needed), no commands when the motor
// lag is fitted, neither rotor speeds nor commands, a plant start point that is not valid, a fit
// above options.max_memory_mb. Ceres' own log (Google logging on stderr: residual blocks it could
// not evaluate, with their values) is silenced while it runs; the report says what matters.
IdentifyReport identify_plant(const FlightRecord& record, const PlantParams& start,
                              const IdentifyOptions& options);

}  // namespace quadtune
