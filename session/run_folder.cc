#include "session/run_folder.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "session/run_lock.h"
#include "session/stop_signal.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

namespace fs = std::filesystem;

constexpr const char* kWriteCheck = ".quadtune-write-check";

}  // namespace

void prepare_output_folder(const std::string& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    throw UsageError(
        fmt::format("option 'out' = {}: cannot create the folder ({}); must be a "
                    "folder that can be created and written",
                    quote(out), ec ? ec.message() : "a file is in the way"));
  }
  // A name of this process's own, created and removed, never renamed: runs started together
  // into one folder each check their own file, and the folder's lock, taken next, decides which
  // of them runs.
  const std::string check = fmt::format("{}/{}-{}", out, kWriteCheck, ::getpid());
  const int fd = ::open(check.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw UsageError(fmt::format(
        "option 'out' = {}: files cannot be written in the folder ({}); must be a writable folder",
        quote(out), std::strerror(errno)));
  }
  ::close(fd);
  ::unlink(check.c_str());
}

void check_output_file(const std::string& option, const std::string& path, bool overwrite) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (path.empty() || fs::is_directory(status)) {
    throw UsageError(
        fmt::format("option '{}' = {}: is {}; must be a file name in a writable folder", option,
                    quote(path), path.empty() ? "empty" : "a folder"));
  }
  if (fs::is_regular_file(status) && !overwrite) {
    throw UsageError(fmt::format(
        "option '{}' = {}: the file exists; give --overwrite to replace it, or another name",
        option, quote(path)));
  }
  refuse_a_folder_in_use(path);
}

void refuse_to_replace_a_run(const std::string& out, bool overwrite,
                             const std::vector<std::string>& files, const std::string& command) {
  if (overwrite) return;
  bool holds_a_run = false;
  for (const std::string& file : files) holds_a_run = holds_a_run || fs::exists(out + "/" + file);
  if (!holds_a_run) return;
  if (read_text(out + "/summary.json").find("\"status\": \"complete\"") != std::string::npos) {
    throw UsageError(fmt::format(
        "option 'out' = {}: the folder holds a finished run; give --overwrite to replace it, or "
        "another --out",
        quote(out)));
  }
  throw UsageError(fmt::format(
      "option 'out' = {}: the folder holds an unfinished run; continue it with quadtune {} "
      "--resume {}, or give --overwrite to start again",
      quote(out), command, out));
}

void remove_stale_temporaries(const std::string& dir, const std::vector<std::string>& files) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kWriteCheck, 0) == 0) fs::remove(entry.path(), ec);
    for (const std::string& file : files) {
      if (name.rfind(file + ".tmp-", 0) == 0) fs::remove(entry.path(), ec);
    }
  }
}

std::vector<std::string> resume_arguments(const po::variables_map& vm,
                                          const std::vector<std::string>& kept,
                                          const std::string& command) {
  const std::string dir = vm["resume"].as<std::string>();
  std::vector<std::string> allowed = {"resume"};
  allowed.insert(allowed.end(), kept.begin(), kept.end());
  reject_given_options(
      vm, allowed,
      "cannot be given with --resume: a resumed run takes every option from its config.ini "
      "(only --threads may be given)");
  if (!dir.empty() && !fs::exists(dir)) {
    throw UsageError(fmt::format(
        "option 'resume' = {}: nothing to resume, the folder does not exist (a run stopped this "
        "early wrote nothing); start the run without --resume",
        quote(dir)));
  }
  if (!fs::is_directory(dir)) {
    throw UsageError(fmt::format("option 'resume' = {}: must be the output folder of a {}",
                                 quote(dir), command));
  }
  if (!fs::exists(dir + "/config.ini")) {
    throw UsageError(fmt::format(
        "option 'resume' = {}: nothing to resume there, it has no config.ini (a {} writes it "
        "before anything else); start the run without --resume",
        quote(dir), command));
  }
  // config.ini's first line names the command that wrote it ("# quadtune pareto options"): a
  // folder of the other command is said to be one, not read key by key as this command's.
  std::ifstream config(dir + "/config.ini");
  std::string first;
  std::getline(config, first);
  const std::string prefix = "# quadtune ", suffix = " options";
  if (first.rfind(prefix, 0) == 0 && first.size() > prefix.size() + suffix.size() &&
      first.compare(first.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::string writer =
        first.substr(prefix.size(), first.size() - prefix.size() - suffix.size());
    if (writer != command) {
      throw UsageError(fmt::format(
          "option 'resume' = {}: this folder holds a {} run, not a {} run; resume it with "
          "quadtune {} --resume {}",
          quote(dir), writer, command, writer, shell_quote(dir)));
    }
  }
  std::vector<std::string> args = {"--config", dir + "/config.ini", "--out", dir};
  for (const std::string& name : kept) {
    if (vm.count(name) && !vm[name].defaulted()) {
      const boost::any& v = vm[name].value();
      if (const auto* i = boost::any_cast<int>(&v))
        args.push_back(fmt::format("--{}={}", name, *i));
      if (const auto* l = boost::any_cast<long>(&v))
        args.push_back(fmt::format("--{}={}", name, *l));
      if (const auto* d = boost::any_cast<double>(&v))
        args.push_back(fmt::format("--{}={}", name, *d));
      if (const auto* b = boost::any_cast<bool>(&v))
        args.push_back(fmt::format("--{}={}", name, *b ? "true" : "false"));
    }
  }
  return args;
}

std::string start_afresh_advice(const std::string& command, const std::string& out) {
  return fmt::format(
      "start it afresh, replacing its files: quadtune {} --config {} --out {} --overwrite", command,
      shell_quote(out + "/config.ini"), shell_quote(out));
}

void check_logged_options(const std::vector<std::string>& logged_comments,
                          const std::vector<std::string>& header, const std::string& out,
                          const std::string& file, const std::string& command) {
  std::vector<std::string> logged, now;
  for (const std::string& line : logged_comments) {
    if (line.rfind("config ", 0) == 0) logged.push_back(line);
  }
  for (const std::string& line : header) {
    if (line.rfind("config ", 0) == 0) now.push_back(line);
  }
  if (logged != now) {
    throw std::runtime_error(fmt::format(
        "cannot resume {}: {} was written with other options than config.ini now gives ({}); {}",
        quote(out), file, first_difference(logged, now), start_afresh_advice(command, out)));
  }
}

std::string input_file_digests(const po::variables_map& vm) {
  std::string out;
  for (const char* option : {"plant-file", "model-file", "gains"}) {
    if (vm.count(option) == 0) continue;
    const std::string path = vm[option].as<std::string>();
    if (path == "published") continue;
    // FNV-1a over the bytes: a change of the file shows, which is all a resume needs to know.
    std::uint64_t hash = 14695981039346656037ull;
    for (const unsigned char c : read_text(path)) hash = (hash ^ c) * 1099511628211ull;
    out += fmt::format("# {} {} holds fnv1a-64 {:016x}\n", option, path, hash);
  }
  return out;
}

bool holds_complete_run(const std::string& dir, long evaluations) {
  const std::string summary = read_text(dir + "/summary.json");
  return summary.find("\"status\": \"complete\"") != std::string::npos &&
         summary_number(summary, "evaluations") == evaluations;
}

int report_stop_signal(std::ostream& err, const std::string& command, bool complete,
                       long evaluations, const std::string& out) {
  const int signal = stop_signal();
  if (signal == 0) return 0;
  if (complete) {
    fmt::print(err, "quadtune {}: {} received after the run had finished; {} is complete\n",
               command, signal_name(signal), out);
  } else {
    fmt::print(err,
               "quadtune {}: stopped by {} after {} evaluations, every file complete; continue "
               "with: quadtune {} --resume {}\n",
               command, signal_name(signal), evaluations, command, out);
  }
  return 128 + signal;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t start = 0, end; start < text.size(); start = end + 1) {
    end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
  }
  return lines;
}

long summary_number(const std::string& json, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const auto at = json.find(tag);
  if (at == std::string::npos) return -1;
  try {
    return std::stol(json.substr(at + tag.size()));
  } catch (const std::exception&) {
    return -1;
  }
}

std::string first_difference(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "(nothing)";
    const std::string y = i < b.size() ? b[i] : "(nothing)";
    if (x != y) return fmt::format("{} against {}", quote(x), quote(y));
  }
  return "";
}

}  // namespace quadtune
