// A flat JSON object written in insertion order; enough for the CLI's machine-readable output.
// Numbers use the shortest representation that reads back to the same double; a non-finite
// number, which JSON cannot hold, is written as null.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/gains.h"

namespace quadtune {

class JsonObject {
 public:
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, std::int64_t value);
  JsonObject& add(std::string_view key, int value) { return add(key, std::int64_t{value}); }
  JsonObject& add(std::string_view key, std::uint64_t value);
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) {
    return add(key, std::string_view(value));
  }
  // `json` must already be valid JSON (a nested object or an array).
  JsonObject& add_raw(std::string_view key, std::string json);

  // One line, or indented by two spaces a member when `pretty`.
  std::string str(bool pretty = true) const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

std::string json_quote(std::string_view text);
// ["a", "b", ...] on one line.
std::string json_string_array(const std::vector<std::string>& items);
// {"kp": ..., "kd": ..., ..., "b4": ...} on one line: the 14 gains by name.
std::string gains_json(const Gains& gains);
std::string json_number(double value);

}  // namespace quadtune
