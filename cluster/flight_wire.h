// A batch of rollouts as bytes, for another process of the same binary (an MPI rank), and the
// results back. The pieces flights share by reference (the controller's model, the trajectory)
// travel once per batch; each flight carries its gains, scenario, simulation options and CrazyS
// constants. Values travel as their bytes: the processes of a job run one binary on one kind of
// machine, and a value copied byte for byte flies bit for bit the same. The padding between a
// struct's members is sent as zeros, never as whatever the memory held.
//
// The messages of a job: rank 0 sends each rank a batch (its number, the threads, the flights),
// the rank replies (ok or not, the batch's number, its flying time, the results or the error).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"

namespace quadtune {

namespace wire_detail {
template <typename T>
struct IsSpanOrView : std::false_type {};
template <typename T, std::size_t N>
struct IsSpanOrView<std::span<T, N>> : std::true_type {};
template <typename C, typename Traits>
struct IsSpanOrView<std::basic_string_view<C, Traits>> : std::true_type {};
template <typename T>
struct ArrayElement {
  using type = T;
};
template <typename T, std::size_t N>
struct ArrayElement<std::array<T, N>> : ArrayElement<T> {};
template <typename T, std::size_t N>
struct ArrayElement<T[N]> : ArrayElement<T> {};
}  // namespace wire_detail

// Values that travel as their bytes: plain numbers, enums, Eigen's fixed-size vectors (arrays of
// doubles, which Eigen does not declare trivially copyable only because it writes its own copy
// assignment) and structs of those. Refused: what owns memory (a std::vector, a string: a
// destructor of its own), and what points at memory, a pointer or a span or string_view, alone or
// as the elements of an array, since the bytes would be an address in this process. (A pointer
// member inside a struct is not seen here: C++ cannot list a struct's members; the structs of the
// wire hold none.)
template <typename T, typename E = typename wire_detail::ArrayElement<T>::type>
inline constexpr bool kTravelsAsBytes =
    std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T> && !std::is_pointer_v<E> &&
    !std::is_member_pointer_v<E> && !std::is_reference_v<E> &&
    !wire_detail::IsSpanOrView<std::remove_cv_t<E>>::value;

std::vector<char> encode_flights(const RolloutInputs* const* inputs, std::size_t count);

// The flights of encode_flights' bytes, owned here; inputs()[i] is flight i.
class DecodedFlights {
 public:
  // Throws std::runtime_error when the bytes are not a whole batch.
  explicit DecodedFlights(std::span<const char> bytes);
  DecodedFlights(const DecodedFlights&) = delete;
  DecodedFlights& operator=(const DecodedFlights&) = delete;

  const RolloutInputs* const* inputs() const { return pointers_.data(); }
  std::size_t size() const { return pointers_.size(); }

  struct Flight {
    Gains gains;
    Scenario scenario;
    SimulationOptions options;
    CrazySExtras crazys;
    std::uint32_t model = 0, trajectory = 0;  // Indices into the shared pieces.
    // Index of the plant's vehicle among the batch's plant vehicles; kModelPlant: the model.
    std::uint32_t plant = kModelPlant;
  };
  static constexpr std::uint32_t kModelPlant = 0xffffffffu;

 private:
  std::vector<VehicleParams> models_;
  std::vector<VehicleParams> plants_;
  std::vector<QuinticTrajectory> trajectories_;
  std::vector<Flight> flights_;
  std::vector<RolloutInputs> inputs_;
  std::vector<const RolloutInputs*> pointers_;
};

// Results as bytes and back (decode throws std::runtime_error unless `bytes` holds `count`).
std::vector<char> encode_results(std::span<const RolloutResult> results);
void decode_results(std::span<const char> bytes, RolloutResult* results, std::size_t count);

// Rank 0 to a rank: batch number `batch` (the runner counts its batches from 0), the OpenMP
// threads to fly it on, and encode_flights' bytes.
std::vector<char> encode_batch(std::uint64_t batch, std::int32_t threads,
                               const RolloutInputs* const* inputs, std::size_t count);
struct BatchMessage {
  std::uint64_t batch = 0;
  std::int32_t threads = 0;
  std::span<const char> flights;  // For DecodedFlights.
};
// Throws std::runtime_error when the message is shorter than its header.
BatchMessage decode_batch(std::span<const char> message);

// A rank's reply to a batch: its results, or why it could not fly it; the batch's number and the
// seconds it spent.
std::vector<char> encode_reply(std::uint64_t batch, double busy_s,
                               std::span<const RolloutResult> results);
std::vector<char> encode_error_reply(std::uint64_t batch, double busy_s, std::string_view error);
struct Reply {
  bool ok = false;
  std::uint64_t batch = 0;
  double busy_s = 0.0;
  std::span<const char> body;  // encode_results' bytes, or the error's text.
};
// Throws std::runtime_error when the reply is shorter than its header.
Reply decode_reply(std::span<const char> reply);

// Rank 0's reading of the replies to batch `batch`, once every rank's is in, so that none is left
// queued to be taken for a later batch's: replies[r] is rank r's (rank 0's, and those of ranks
// with an empty block [bounds[r], bounds[r + 1]), unused). Each ok reply's results go to
// results[bounds[r] ...], each rank's time to busy[r]. After reading them all, throws
// std::runtime_error for the first rank whose reply is an error, is cut short, answers another
// batch or holds another number of results than its block.
void read_replies(std::uint64_t batch, const std::vector<std::vector<char>>& replies,
                  const std::vector<std::size_t>& bounds, RolloutResult* results,
                  std::vector<double>& busy);

}  // namespace quadtune
