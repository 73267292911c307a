#include "io/option_values.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <type_traits>
#include <utility>

#include <boost/lexical_cast.hpp>
#include <fmt/format.h>

#include "io/option_errors.h"
#include "io/usage_error.h"

namespace quadtune {

bool parse_number(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && ptr == end && std::isfinite(value);
}

namespace {

using option_detail::BadValue;
using option_detail::DescribedValue;
using option_detail::join;

// A typed_value whose tokens are parsed and checked by `check` instead of lexical_cast, so the
// stored value is the plain T that vm[name].as<T>() returns.
template <typename T>
class CheckedValue : public po::typed_value<T>, public DescribedValue {
 public:
  CheckedValue(ValueCheck<T> check, std::string allowed)
      : po::typed_value<T>(nullptr), check_(std::move(check)), allowed_(std::move(allowed)) {}

  void xparse(boost::any& store, const std::vector<std::string>& tokens) const override {
    if (tokens.empty()) {  // A switch given alone: its implicit value.
      po::typed_value<T>::xparse(store, tokens);
      return;
    }
    if (!store.empty()) throw po::multiple_occurrences();
    const std::string token = join(tokens, " ");
    T value{};
    const std::string problem = tokens.size() == 1 ? check_(token, value) : allowed_;
    if (!problem.empty()) throw BadValue(token, problem);
    store = boost::any(value);
  }
  const std::string& allowed() const override { return allowed_; }

  // --help's "arg (=0.15)": Boost writes a double default with 17 digits (0.14999999999999999);
  // this shows its shortest text that reads back to the same double.
  std::string name() const override {
    std::string text = po::typed_value<T>::name();
    if constexpr (std::is_floating_point_v<T>) {
      boost::any value;
      if (this->apply_default(value)) {
        const T v = boost::any_cast<T>(value);
        const std::string boost_text = "(=" + boost::lexical_cast<std::string>(v) + ")";
        const auto at = text.rfind(boost_text);
        if (at != std::string::npos) text.replace(at, boost_text.size(), fmt::format("(={})", v));
      }
    }
    return text;
  }

 private:
  ValueCheck<T> check_;
  std::string allowed_;
};

// A repeatable text option: each occurrence appends.
class CheckedList : public po::typed_value<std::vector<std::string>>, public DescribedValue {
 public:
  CheckedList(ValueCheck<std::string> check, std::string allowed)
      : po::typed_value<std::vector<std::string>>(nullptr),
        check_(std::move(check)),
        allowed_(std::move(allowed)) {}

  void xparse(boost::any& store, const std::vector<std::string>& tokens) const override {
    if (store.empty()) store = boost::any(std::vector<std::string>());
    auto& items = boost::any_cast<std::vector<std::string>&>(store);
    for (const std::string& token : tokens) {
      std::string value;
      const std::string problem = check_(token, value);
      if (!problem.empty()) throw BadValue(token, problem);
      items.push_back(value);
    }
  }
  const std::string& allowed() const override { return allowed_; }

 private:
  ValueCheck<std::string> check_;
  std::string allowed_;
};

// The whole token as one number of type T (std::from_chars: no locale, no leading space, no
// trailing text); a leading '+' is allowed, as people write it.
template <typename T>
bool parse_whole_number(const std::string& token, T& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+' && last - first > 1 && first[1] != '-') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

template <typename I>
po::typed_value<I>* integer_value(I lower, I upper) {
  const std::string allowed = upper == std::numeric_limits<I>::max()
                                  ? fmt::format("must be an integer >= {}", lower)
                                  : fmt::format("must be an integer in [{}, {}]", lower, upper);
  return new CheckedValue<I>(
      [=](const std::string& token, I& value) {
        return parse_whole_number(token, value) && value >= lower && value <= upper ? std::string()
                                                                                    : allowed;
      },
      allowed);
}

// The rules every text value keeps, so that it reads back from a config file as it was given.
std::string text_problem(const std::string& token) {
  for (const char c : token) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "must be text without control characters";
  }
  if (token.find(" #") != std::string::npos || token.find("\t#") != std::string::npos) {
    return "must not hold ' #', which a config file reads as the start of a comment";
  }
  return "";
}

}  // namespace

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above_lower = lower_open ? x > lower : x >= lower;
  const bool below_upper = upper_open ? x < upper : x <= upper;
  return above_lower && below_upper;
}

std::string Range::describe() const {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  if (!has_lower && !has_upper) return "a finite number";
  if (!has_upper) return fmt::format("a finite number {} {}", lower_open ? ">" : ">=", lower);
  if (!has_lower) return fmt::format("a finite number {} {}", upper_open ? "<" : "<=", upper);
  return fmt::format("a number in {}{}, {}{}", lower_open ? "(" : "[", lower, upper,
                     upper_open ? ")" : "]");
}

po::typed_value<double>* number(Range range) {
  const std::string allowed = "must be " + range.describe();
  return new CheckedValue<double>(
      [=](const std::string& token, double& value) {
        return parse_whole_number(token, value) && range.contains(value) ? std::string() : allowed;
      },
      allowed);
}

po::typed_value<int>* integer(int lower, int upper) { return integer_value(lower, upper); }
po::typed_value<long>* integer(long lower, long upper) { return integer_value(lower, upper); }

po::typed_value<bool>* switch_value(bool default_value) {
  auto* value = optional_switch();
  value->default_value(default_value);
  return value;
}

po::typed_value<bool>* optional_switch() {
  const std::string allowed = "must be true or false (or yes/no, on/off, 1/0)";
  auto* value = new CheckedValue<bool>(
      [=](const std::string& token, bool& v) {
        std::string word = token;
        std::transform(word.begin(), word.end(), word.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (word == "true" || word == "yes" || word == "on" || word == "1") {
          v = true;
        } else if (word == "false" || word == "no" || word == "off" || word == "0") {
          v = false;
        } else {
          return allowed;
        }
        return std::string();
      },
      allowed);
  value->implicit_value(true);
  return value;
}

namespace {

// The rule of text() and text_list(): text_problem's, then `check`'s.
ValueCheck<std::string> text_rule(ValueCheck<std::string> check) {
  return [check](const std::string& token, std::string& value) {
    value = token;
    std::string problem = text_problem(token);
    if (problem.empty() && check) problem = check(token, value);
    return problem;
  };
}

}  // namespace

po::typed_value<std::string>* text(ValueCheck<std::string> check) {
  return new CheckedValue<std::string>(text_rule(std::move(check)), "must be text");
}

po::typed_value<std::string>* one_of(const std::vector<std::string>& words) {
  std::string list;
  for (std::size_t i = 0; i < words.size(); ++i) {
    list += fmt::format("{}'{}'", i == 0 ? "" : i + 1 == words.size() ? " or " : ", ", words[i]);
  }
  const std::string allowed = "must be " + list;
  return new CheckedValue<std::string>(
      [=](const std::string& token, std::string& value) {
        value = token;
        return std::find(words.begin(), words.end(), token) != words.end() ? std::string()
                                                                           : allowed;
      },
      allowed);
}

po::typed_value<std::string>* unsigned_text() {
  const std::string allowed = "must be an unsigned integer below 2^64";
  return new CheckedValue<std::string>(
      [=](const std::string& token, std::string& value) {
        std::uint64_t parsed = 0;
        value = token;
        const char* end = token.data() + token.size();
        const auto [ptr, ec] = std::from_chars(token.data(), end, parsed);
        return !token.empty() && ec == std::errc() && ptr == end ? std::string() : allowed;
      },
      allowed);
}

po::typed_value<std::vector<std::string>>* text_list(ValueCheck<std::string> check) {
  return new CheckedList(text_rule(std::move(check)), "must be text");
}

std::uint64_t parse_unsigned(const std::string& text, const std::string& option) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(fmt::format("option '{}' = {}: must be an unsigned integer below 2^64", option,
                                 quote(text)));
  }
  return value;
}

}  // namespace quadtune
