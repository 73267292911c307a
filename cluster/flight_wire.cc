#include "cluster/flight_wire.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

namespace quadtune {

namespace {

// Values that travel as their bytes: plain numbers, enums and Eigen's fixed-size vectors (arrays
// of doubles, which Eigen does not declare trivially copyable only because it writes its own copy
// assignment). A member that owns memory (a std::vector, a string) has a destructor of its own and
// fails here, instead of sending a pointer.
template <typename T>
constexpr bool kTravelsAsBytes = std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T>;
static_assert(kTravelsAsBytes<VehicleParams>);
static_assert(kTravelsAsBytes<Waypoint>);
static_assert(kTravelsAsBytes<DecodedFlights::Flight>);
static_assert(kTravelsAsBytes<RolloutResult>);

template <typename T>
void put(std::vector<char>& out, const T& value) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, static_cast<const void*>(&value), sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::span<const char> bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    if (bytes_.size() - at_ < sizeof(T)) {
      throw std::runtime_error(
          fmt::format("a batch of flights is cut short at byte {} of {}", at_, bytes_.size()));
    }
    T value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::span<const char> bytes_;
  std::size_t at_ = 0;
};

// The index of `p` in `seen`, added at the end if new.
template <typename T>
std::uint32_t index_of(std::vector<const T*>& seen, const T* p) {
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i] == p) return static_cast<std::uint32_t>(i);
  }
  seen.push_back(p);
  return static_cast<std::uint32_t>(seen.size() - 1);
}

// The index of a plant vehicle equal (byte for byte) to `v` in `seen`, added at the end if new:
// the flights of a batch carry copies of a few plants.
std::uint32_t index_of_value(std::vector<VehicleParams>& seen, const VehicleParams& v) {
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (std::memcmp(static_cast<const void*>(&seen[i]), static_cast<const void*>(&v),
                    sizeof(VehicleParams)) == 0) {
      return static_cast<std::uint32_t>(i);
    }
  }
  seen.push_back(v);
  return static_cast<std::uint32_t>(seen.size() - 1);
}

}  // namespace

std::vector<char> encode_flights(const RolloutInputs* const* inputs, std::size_t count) {
  std::vector<const VehicleParams*> models;
  std::vector<const QuinticTrajectory*> trajectories;
  std::vector<VehicleParams> plants;
  std::vector<DecodedFlights::Flight> flights(count);
  for (std::size_t i = 0; i < count; ++i) {
    const RolloutInputs& in = *inputs[i];
    flights[i] = {in.gains,
                  in.scenario,
                  in.options,
                  in.crazys,
                  index_of(models, &in.model),
                  index_of(trajectories, &in.trajectory),
                  in.plant_vehicle ? index_of_value(plants, *in.plant_vehicle)
                                   : DecodedFlights::kModelPlant};
  }
  std::vector<char> out;
  out.reserve(64 + models.size() * sizeof(VehicleParams) + count * sizeof(flights[0]));
  put<std::uint64_t>(out, models.size());
  for (const VehicleParams* m : models) put(out, *m);
  put<std::uint64_t>(out, plants.size());
  for (const VehicleParams& p : plants) put(out, p);
  put<std::uint64_t>(out, trajectories.size());
  for (const QuinticTrajectory* t : trajectories) {
    put<std::uint64_t>(out, t->waypoints().size());
    for (const Waypoint& w : t->waypoints()) put(out, w);
  }
  put<std::uint64_t>(out, count);
  for (const DecodedFlights::Flight& f : flights) put(out, f);
  return out;
}

DecodedFlights::DecodedFlights(std::span<const char> bytes) {
  Reader in(bytes);
  const auto n_models = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_models; ++i) models_.push_back(in.get<VehicleParams>());
  const auto n_plants = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_plants; ++i) plants_.push_back(in.get<VehicleParams>());
  const auto n_trajectories = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_trajectories; ++i) {
    std::vector<Waypoint> waypoints(in.get<std::uint64_t>());
    for (Waypoint& w : waypoints) w = in.get<Waypoint>();
    // Rebuilt from its waypoints by the same code: the same segments, bit for bit.
    trajectories_.emplace_back(std::move(waypoints));
  }
  const auto n_flights = in.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n_flights; ++i) flights_.push_back(in.get<Flight>());
  if (!in.done()) throw std::runtime_error("a batch of flights has bytes after its last flight");
  inputs_.reserve(flights_.size());
  for (const Flight& f : flights_) {
    if (f.model >= models_.size() || f.trajectory >= trajectories_.size() ||
        (f.plant != kModelPlant && f.plant >= plants_.size())) {
      throw std::runtime_error(
          "a flight of a batch names a model, trajectory or plant it does not hold");
    }
    inputs_.push_back({models_[f.model], f.gains, trajectories_[f.trajectory], f.scenario,
                       f.options, f.crazys,
                       f.plant == kModelPlant ? std::nullopt
                                              : std::optional<VehicleParams>(plants_[f.plant])});
  }
  for (const RolloutInputs& i : inputs_) pointers_.push_back(&i);
}

std::vector<char> encode_results(std::span<const RolloutResult> results) {
  std::vector<char> out(results.size_bytes());
  if (!results.empty())
    std::memcpy(out.data(), static_cast<const void*>(results.data()), out.size());
  return out;
}

void decode_results(std::span<const char> bytes, RolloutResult* results, std::size_t count) {
  if (bytes.size() != count * sizeof(RolloutResult)) {
    throw std::runtime_error(fmt::format("{} bytes of results where {} flights need {}",
                                         bytes.size(), count, count * sizeof(RolloutResult)));
  }
  if (count > 0) std::memcpy(static_cast<void*>(results), bytes.data(), bytes.size());
}

}  // namespace quadtune
