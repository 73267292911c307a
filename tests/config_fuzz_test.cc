// The config and command-line parsers against thousands of malformed inputs (truncated lines,
// binary bytes, huge and non-finite numbers, repeated keys, random mutations of a valid config):
// every input either parses into a valid job or throws UsageError, never anything else. A config
// that parses also reads back to itself, which is what lets `tune --resume` rebuild a run from its
// config.ini.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/cost_options.h"
#include "io/flight_options.h"
#include "io/option_parsing.h"
#include "io/tune_job.h"
#include "io/usage_error.h"

namespace quadtune {
namespace {

constexpr std::uint64_t kSeed = 20261214;

const std::vector<std::string>& nasty_values() {
  static const std::vector<std::string> values = {
      "nan",
      "NaN",
      "-nan",
      "inf",
      "-inf",
      "infinity",
      "1e999",
      "-1e999",
      "1e308",
      "-1e308",
      "4.9e-324",
      "1e-320",
      "99999999999999999999",
      "-99999999999999999999",
      "9223372036854775807",
      "9223372036854775808",
      "2147483648",
      "-2147483649",
      "-1",
      "0",
      "-0",
      "",
      " ",
      "+",
      "-",
      ".",
      "1,5",
      "1.5.5",
      "0x10",
      "1e",
      "e5",
      "five",
      "true",
      "yes",
      "maybe",
      "all",
      "kp,kd",
      "kd=1:2",
      "kd=2:1",
      "kz=1:2",
      "published",
      "design",
      "crazys",
      "cmaes",
      "bobyqa",
      "mean",
      "cvar",
      "0,0,0,0; 1,0,0,1",
      "0,0,0,0; 0,1,1,1",
      "0,0,0,0",
      "1;2;3",
      "\xff\xfe\xfd",
      "\x01\x02",
      std::string(5000, '9'),
      std::string(300, 'a'),
      "a #b",
      "=",
      "==",
      "[x]",
      "#",
      "\t1\t",
  };
  return values;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7f ? std::string(1, c) : "\\x" + std::to_string(u);
  }
  return out.substr(0, 2000);
}

class Fuzz : public ::testing::Test {
 protected:
  Fuzz() {
    cli_.add(tune_cli_options()).add(tune_hidden_options());
    configurable_.add(tune_configurable_options());
    base_vm_ = parse_arguments({}, cli_, configurable_);
    valid_ = format_config(base_vm_, configurable_);
    for (std::size_t start = 0, end; start < valid_.size(); start = end + 1) {
      end = valid_.find('\n', start);
      lines_.push_back(valid_.substr(start, end - start));
    }
  }

  std::string random_value() {
    const auto& values = nasty_values();
    return values[engine_() % values.size()];
  }

  std::string random_key() {
    const auto& options = configurable_.options();
    std::string key = options[engine_() % options.size()]->long_name();
    if (engine_() % 4 == 0 && !key.empty()) key[engine_() % key.size()] = 'a' + engine_() % 26;
    return key;
  }

  // A valid config with one to four mutations.
  std::string mutate() {
    std::vector<std::string> lines = lines_;
    const int mutations = 1 + static_cast<int>(engine_() % 4);
    for (int m = 0; m < mutations; ++m) {
      const std::size_t i = engine_() % lines.size();
      switch (engine_() % 10) {
        case 0:  // A value replaced.
          lines[i] = lines[i].substr(0, lines[i].find('=') + 1) + " " + random_value();
          break;
        case 1:  // A line truncated.
          lines[i] = lines[i].substr(0, engine_() % (lines[i].size() + 1));
          break;
        case 2:  // A line repeated.
          lines.push_back(lines[i]);
          break;
        case 3: {  // Its '=' lost.
          const auto eq = lines[i].find('=');
          if (eq != std::string::npos) lines[i].erase(eq, 1);
          break;
        }
        case 4:  // A random key and value.
          lines.push_back(random_key() + " = " + random_value());
          break;
        case 5: {  // Binary bytes.
          std::string bytes;
          for (int k = 0, n = 1 + static_cast<int>(engine_() % 16); k < n; ++k) {
            bytes += static_cast<char>(engine_() % 256);
          }
          lines[i].insert(engine_() % (lines[i].size() + 1), bytes);
          break;
        }
        case 6:  // A byte flipped.
          if (!lines[i].empty()) lines[i][engine_() % lines[i].size()] ^= 1 << (engine_() % 8);
          break;
        case 7:  // CRLF, a comment, a blank, a section.
          lines[i] += std::vector<std::string>{"\r", " # note", "   ", ""}[engine_() % 4];
          if (engine_() % 8 == 0) lines.insert(lines.begin(), "[section]");
          break;
        case 8:  // A key without a value, or a value without a key.
          lines[i] = engine_() % 2 ? random_key() + " =" : "= " + random_value();
          break;
        case 9:  // A number at the edge of its type.
          lines[i] =
              lines[i].substr(0, lines[i].find('=') + 1) + " " +
              std::vector<std::string>{"2147483647", "-2147483648", "1e300",     "1e-300",
                                       "0.0",        "1000000000",  "1000000001"}[engine_() % 7];
          break;
      }
    }
    std::string text = engine_() % 16 == 0 ? "\xEF\xBB\xBF" : "";
    for (const std::string& line : lines) text += line + "\n";
    if (engine_() % 4 == 0) text.resize(engine_() % (text.size() + 1));  // Truncated file.
    return text;
  }

  // Parses `text` as a tune config and reads the job; returns false on a UsageError. Any other
  // exception fails the test.
  bool parse_tune(const std::string& text) {
    po::variables_map vm = base_vm_;
    try {
      parse_config_text(text, "config file 'fuzz.ini'", configurable_, vm, &cli_);
      po::notify(vm);
      const TuneJob job = read_job(vm);
      EXPECT_GE(job.settings.budget_rollouts, 1);
      EXPECT_TRUE(std::isfinite(job.problem.weights.failure_base));
      // What parses must read back to itself: config.ini is how --resume rebuilds a run.
      const std::string formatted = format_config(vm, configurable_);
      po::variables_map again = base_vm_;
      parse_config_text(formatted, "formatted", configurable_, again, &cli_);
      EXPECT_EQ(format_config(again, configurable_), formatted) << escaped(text);
      return true;
    } catch (const UsageError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << escaped(message);
      EXPECT_FALSE(message.empty());
      return false;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a UsageError: " << e.what() << "\ninput: " << escaped(text);
    } catch (...) {
      ADD_FAILURE() << "unknown exception\ninput: " << escaped(text);
    }
    return false;
  }

  std::mt19937_64 engine_{kSeed};
  po::options_description cli_;
  po::options_description configurable_;
  po::variables_map base_vm_;
  std::string valid_;
  std::vector<std::string> lines_;
};

TEST_F(Fuzz, TheValidConfigParses) { EXPECT_TRUE(parse_tune(valid_)); }

TEST_F(Fuzz, MutatedConfigsParseOrThrowUsageErrorOnly) {
  int parsed = 0;
  constexpr int kInputs = 4000;
  for (int i = 0; i < kInputs; ++i) parsed += parse_tune(mutate());
  // Both outcomes occur: the mutations are neither all harmless nor all fatal.
  EXPECT_GT(parsed, kInputs / 50);
  EXPECT_LT(parsed, kInputs - kInputs / 50);
}

TEST_F(Fuzz, RandomBytesThrowUsageErrorOnly) {
  for (int i = 0; i < 1000; ++i) {
    std::string text;
    for (int k = 0, n = static_cast<int>(engine_() % 400); k < n; ++k) {
      text += static_cast<char>(engine_() % 256);
    }
    parse_tune(text);
  }
}

TEST_F(Fuzz, RandomCommandLinesThrowUsageErrorOnly) {
  po::options_description simulate_options;
  simulate_options.add(flight_options()).add(cost_options());
  po::options_description simulate_cli;
  simulate_cli.add_options()("json", "")("trace", po::value<std::string>(), "");
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::string> args;
    for (int k = 0, n = static_cast<int>(engine_() % 6); k < n; ++k) {
      switch (engine_() % 4) {
        case 0:
          args.push_back("--" + random_key());
          args.push_back(random_value());
          break;
        case 1:
          args.push_back("--" + random_key() + "=" + random_value());
          break;
        case 2:
          args.push_back(random_value());
          break;
        case 3:
          args.push_back("--" + random_key());
          break;
      }
    }
    try {
      const po::variables_map vm = parse_arguments(args, simulate_cli, simulate_options);
      read_flight_setup(vm);
      read_cost_weights(vm);
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      std::string joined;
      for (const std::string& a : args) joined += " [" + a + "]";
      ADD_FAILURE() << "not a UsageError: " << e.what() << "\nargs:" << escaped(joined);
    }
  }
}

TEST_F(Fuzz, MalformedGainsFilesThrowUsageErrorOnly) {
  const auto path = std::filesystem::temp_directory_path() / "quadtune_fuzz_gains.ini";
  const std::string valid = format_gains_ini(published_gains(), {"fuzz"});
  for (int i = 0; i < 300; ++i) {
    std::string text = valid;
    for (int m = 0, n = 1 + static_cast<int>(engine_() % 3); m < n; ++m) {
      const std::size_t at = engine_() % (text.size() + 1);
      switch (engine_() % 4) {
        case 0:
          text.insert(at, random_value());
          break;
        case 1:
          text.resize(at);
          break;
        case 2:
          text.insert(at, "\nkd = " + random_value() + "\n");
          break;
        case 3:
          if (at < text.size()) text[at] = static_cast<char>(engine_() % 256);
          break;
      }
    }
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    try {
      const Gains g = read_gains_file(path.string());
      validate(g);
    } catch (const UsageError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a UsageError: " << e.what() << "\ninput: " << escaped(text);
    }
  }
}

}  // namespace
}  // namespace quadtune
