// A batch of flights sent as bytes to another rank flies there to the same bits as here, a
// message cut short is refused rather than flown, the bytes hold no padding of the memory they
// came from, rank 0 reads every reply before it reports a failure, and what cannot travel as bytes
// is refused at compile time.
#include "cluster/flight_wire.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <mpi.h>

#include "cluster/mpi_job.h"
#include "tuner/flight_runner.h"

namespace quadtune {
namespace {

TEST(FlightWire, DecodedFlightsFlyToTheSameBitsAsTheOriginals) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory short_flight({{0, {0, 0, 0}}, {2, {0.3, 0, 0.5}}});
  const QuinticTrajectory other_flight({{0, {0, 0, 0}}, {1.5, {0, -0.4, 0.8}}});
  std::vector<Gains> gains(6, published_gains());
  std::vector<Scenario> scenarios(6);
  std::vector<SimulationOptions> options(6);
  for (int i = 0; i < 6; ++i) {
    gains[i].kd = 1.0 + 0.7 * i;
    scenarios[i].seed = 40 + i;
    scenarios[i].plant = i % 2 ? PlantKind::kDesign : PlantKind::kCrazyS;
    options[i].hold_s = 0.5 + 0.1 * i;
  }
  scenarios[2].mismatch = {1.1, 0.9, 1.05, 0.95, 1.3};
  scenarios[3].disturbances.wind.gust_intensity_m_s = 0.02;
  scenarios[4].disturbances.noise = {0.001, 0.005, 0.002, 0.01};
  scenarios[5].mismatch.thrust_coefficient_scale = 0.6;  // Cannot hold itself up: fails early.
  std::vector<RolloutInputs> inputs;
  for (int i = 0; i < 6; ++i) {
    inputs.push_back(
        {model, gains[i], i < 3 ? short_flight : other_flight, scenarios[i], options[i]});
  }
  std::vector<const RolloutInputs*> pointers;
  for (const RolloutInputs& in : inputs) pointers.push_back(&in);

  std::vector<RolloutResult> here(6), there(6);
  fly_here(pointers.data(), pointers.size(), here.data(), 1);
  const std::vector<char> bytes = encode_flights(pointers.data(), pointers.size());
  const DecodedFlights decoded(bytes);
  ASSERT_EQ(decoded.size(), 6u);
  std::vector<RolloutResult> flown(6);
  fly_here(decoded.inputs(), decoded.size(), flown.data(), 2);
  decode_results(encode_results(flown), there.data(), there.size());
  for (int i = 0; i < 6; ++i) {
    // Byte for byte: every field of the result, padding aside, as the files would print it.
    EXPECT_EQ(here[i].status, there[i].status) << i;
    EXPECT_EQ(here[i].failure_time_s, there[i].failure_time_s) << i;
    EXPECT_EQ(here[i].metrics.rms_position_error_m, there[i].metrics.rms_position_error_m) << i;
    EXPECT_EQ(here[i].metrics.chattering_rad_s2, there[i].metrics.chattering_rad_s2) << i;
    EXPECT_EQ(here[i].metrics.saturation_fraction, there[i].metrics.saturation_fraction) << i;
    EXPECT_EQ(here[i].metrics.flown_time_s, there[i].metrics.flown_time_s) << i;
    EXPECT_EQ(here[i].metrics.rms_axis_error_m, there[i].metrics.rms_axis_error_m) << i;
  }
  EXPECT_NE(here[5].status, RolloutStatus::kOk);
  EXPECT_NE(here[0].metrics.rms_position_error_m, here[3].metrics.rms_position_error_m);
}

// One short flight of the published set, and the pointer a batch of it is.
struct OneFlight {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory{{{0, {0, 0, 0}}, {1, {0, 0, 0.3}}}};
  const Gains gains = published_gains();
  const Scenario scenario;
  const SimulationOptions options;
  const RolloutInputs in{model, gains, trajectory, scenario, options};
  const RolloutInputs* pointer = &in;
};

TEST(FlightWire, AMessageCutShortIsRefused) {
  const OneFlight flight;
  std::vector<char> bytes = encode_flights(&flight.pointer, 1);
  bytes.pop_back();
  EXPECT_THROW(DecodedFlights{bytes}, std::runtime_error);
  bytes.push_back(0);
  bytes.push_back(0);
  EXPECT_THROW(DecodedFlights{bytes}, std::runtime_error);
  RolloutResult result;
  EXPECT_THROW(decode_results(std::vector<char>(3), &result, 1), std::runtime_error);
}

static_assert(kTravelsAsBytes<double> && kTravelsAsBytes<Gains> && kTravelsAsBytes<Scenario>);
static_assert(kTravelsAsBytes<std::array<double, 4>> && kTravelsAsBytes<Eigen::Vector3d>);
static_assert(!kTravelsAsBytes<const double*> && !kTravelsAsBytes<std::array<double*, 2>>);
static_assert(!kTravelsAsBytes<std::span<const double>> && !kTravelsAsBytes<std::string_view>);
static_assert(!kTravelsAsBytes<std::array<std::span<double>, 2>>);
static_assert(!kTravelsAsBytes<std::vector<double>> && !kTravelsAsBytes<std::string>);

#if defined(__has_builtin) && __has_builtin(__builtin_clear_padding)
// Which bytes of a T are padding: 0 in the mask, the rest 0xff.
template <typename T>
std::vector<unsigned char> padding_mask(const T& value) {
  T probe = value;
  std::memset(static_cast<void*>(&probe), 0xff, sizeof(T));
  __builtin_clear_padding(&probe);
  std::vector<unsigned char> mask(sizeof(T));
  std::memcpy(mask.data(), static_cast<const void*>(&probe), sizeof(T));
  return mask;
}

// A T built in place from `value`, with `fill` in every byte of its padding: the padding a copy
// of a struct brings along from wherever its source lived.
template <typename T>
T& with_padding(std::vector<std::unique_ptr<unsigned char[]>>& storage, const T& value,
                unsigned char fill) {
  const std::vector<unsigned char> mask = padding_mask(value);
  storage.emplace_back(new unsigned char[sizeof(T) + alignof(T)]);
  void* raw = storage.back().get();
  std::size_t space = sizeof(T) + alignof(T);
  unsigned char* at = static_cast<unsigned char*>(std::align(alignof(T), sizeof(T), raw, space));
  T* object = new (at) T(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    if (mask[i] == 0) at[i] = fill;
  }
  return *object;
}

template <typename T>
bool has_padding(const T& value) {
  const std::vector<unsigned char> mask = padding_mask(value);
  return std::find(mask.begin(), mask.end(), 0) != mask.end();
}

TEST(FlightWire, TheBytesHoldNoPaddingOfTheMemoryTheyCameFrom) {
  // Else nothing is tested here.
  ASSERT_TRUE(has_padding(published_gains()) && has_padding(Scenario{}));
  const QuinticTrajectory trajectory({{0, {0, 0, 0}}, {1, {0, 0, 0.3}}});
  Gains gains = published_gains();
  gains.structure = flight_stack_structure(0.7);
  Scenario scenario;
  scenario.seed = 5;
  scenario.mismatch.mass_scale = 1.1;
  const SimulationOptions options;
  auto bytes = [&](unsigned char fill) {
    std::vector<std::unique_ptr<unsigned char[]>> storage;
    const RolloutInputs in{with_padding(storage, crazyflie2(), fill),
                           with_padding(storage, gains, fill),
                           trajectory,
                           with_padding(storage, scenario, fill),
                           with_padding(storage, options, fill),
                           {},
                           crazyflie2()};
    const RolloutInputs* pointer = &in;
    std::vector<char> out = encode_flights(&pointer, 1);
    RolloutResult result;
    result.metrics.rms_position_error_m = 0.25;
    const std::vector<char> results =
        encode_results(std::span(&with_padding(storage, result, fill), 1));
    out.insert(out.end(), results.begin(), results.end());
    return out;
  };
  EXPECT_EQ(bytes(0xab), bytes(0xcd));
}
#endif

// Replies of ranks 1 to 3 to batch 7, blocks of 2 flights each; one result each says which.
std::vector<char> ok_reply(std::uint64_t batch, double busy, double marker) {
  std::vector<RolloutResult> results(2);
  for (RolloutResult& r : results) r.failure_value = marker;
  return encode_reply(batch, busy, results);
}

TEST(FlightWire, EveryReplyIsReadBeforeAFailureIsReported) {
  const std::vector<std::size_t> bounds = {0, 2, 4, 6, 8};
  std::vector<RolloutResult> results(8);
  std::vector<double> busy(4, 0.0);
  const std::vector<std::vector<char>> good = {
      {}, ok_reply(7, 0.1, 1.0), ok_reply(7, 0.2, 2.0), ok_reply(7, 0.3, 3.0)};
  read_replies(7, good, bounds, results.data(), busy);
  EXPECT_EQ(results[2].failure_value, 1.0);
  EXPECT_EQ(results[7].failure_value, 3.0);
  EXPECT_EQ(busy[3], 0.3);

  // Rank 1 failed and rank 3 answers batch 6: rank 1 is named, and rank 2's results still land.
  results.assign(8, RolloutResult{});
  const std::vector<std::vector<char>> bad = {{},
                                              encode_error_reply(7, 0.1, "out of memory"),
                                              ok_reply(7, 0.2, 2.0),
                                              ok_reply(6, 0.3, 3.0)};
  try {
    read_replies(7, bad, bounds, results.data(), busy);
    ADD_FAILURE() << "no failure reported";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "rank 1: out of memory");
  }
  EXPECT_EQ(results[4].failure_value, 2.0);
  EXPECT_EQ(results[6].failure_value, 0.0);  // Batch 6's results are not batch 7's.

  const std::vector<std::vector<char>> stale = {
      {}, ok_reply(7, 0.1, 1.0), std::vector<char>(3), ok_reply(6, 0.3, 3.0)};
  try {
    read_replies(7, stale, bounds, results.data(), busy);
    ADD_FAILURE() << "no failure reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 2: a message is cut short"), std::string::npos)
        << e.what();
  }
  const std::vector<std::vector<char>> out_of_step = {
      {}, ok_reply(7, 0.1, 1.0), ok_reply(7, 0.2, 2.0), ok_reply(6, 0.3, 3.0)};
  EXPECT_THROW(
      {
        try {
          read_replies(7, out_of_step, bounds, results.data(), busy);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("rank 3: a reply to batch 6 while batch 7 is in "
                                               "flight"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST(FlightWire, ABatchCarriesItsNumberAndThreads) {
  const OneFlight flight;
  const std::vector<char> message = encode_batch(41, 3, &flight.pointer, 1);
  const BatchMessage m = decode_batch(message);
  EXPECT_EQ(m.batch, 41u);
  EXPECT_EQ(m.threads, 3);
  EXPECT_EQ(DecodedFlights(m.flights).size(), 1u);
  EXPECT_THROW(decode_batch(std::vector<char>(5)), std::runtime_error);
}

TEST(FlightWire, AThreadLevelBelowFunneledIsRefused) {
  EXPECT_NE(thread_level_problem(MPI_THREAD_SINGLE).find("needs MPI_THREAD_FUNNELED"),
            std::string::npos);
  EXPECT_EQ(thread_level_problem(MPI_THREAD_FUNNELED), "");
  EXPECT_EQ(thread_level_problem(MPI_THREAD_MULTIPLE), "");
}

}  // namespace
}  // namespace quadtune
