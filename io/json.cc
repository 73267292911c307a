#include "io/json.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "io/structure_options.h"

namespace quadtune {

std::string json_quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double value) {
  return std::isfinite(value) ? fmt::format("{}", value) : "null";
}

JsonObject& JsonObject::add(std::string_view key, double value) {
  members_.emplace_back(std::string(key), json_number(value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::int64_t value) {
  members_.emplace_back(std::string(key), fmt::format("{}", value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::uint64_t value) {
  members_.emplace_back(std::string(key), fmt::format("{}", value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, bool value) {
  members_.emplace_back(std::string(key), value ? "true" : "false");
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::string_view value) {
  members_.emplace_back(std::string(key), json_quote(value));
  return *this;
}
JsonObject& JsonObject::add_raw(std::string_view key, std::string json) {
  members_.emplace_back(std::string(key), std::move(json));
  return *this;
}

std::string JsonObject::str(bool pretty) const {
  std::string out = "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (i > 0) out += ",";
    if (pretty) out += "\n  ";
    out += json_quote(members_[i].first);
    out += pretty ? ": " : ":";
    out += members_[i].second;
  }
  out += pretty && !members_.empty() ? "\n}" : "}";
  return out;
}

std::string gains_json(const Gains& gains) {
  JsonObject o;
  // The seed's gains as they always were; another law names itself and adds its own gains.
  if (gains.controller != ControllerKind::kSeed) o.add("controller", to_string(gains.controller));
  const auto names = gain_names(gains.controller);
  const auto values = gain_values(gains);
  for (std::size_t i = 0; i < names.size(); ++i) o.add(names[i], values[i]);
  // A structure other than the seed's, by the keys of a gains file, so that the object flies as
  // the file does: switches as booleans, numbers as numbers, words as strings.
  for (const auto& [key, text] : structure_keys(gains.structure)) {
    double number = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, number);
    if (text == "true" || text == "false") {
      o.add(key, text == "true");
    } else if (ec == std::errc() && ptr == end) {
      o.add(key, number);
    } else {
      o.add(key, std::string_view(text));
    }
  }
  return o.str(false);
}

std::string json_string_array(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i == 0 ? "" : ", ") + json_quote(items[i]);
  }
  return out + "]";
}

}  // namespace quadtune
