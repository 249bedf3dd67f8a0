#include <Eigen/Dense>
#include "cli_util.hpp"

#include <unistd.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace imualign::cli {

void add_suspect_p_value_option(CLI::App* app, double& p_value) {
  app->add_option("--suspect-p-value", p_value,
                  "Residual check: flag the result SUSPECT (exit 3) when the chi-squared p-value of its residuals "
                  "against the noise is below this (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
}

int suspect_exit_code(const char* command, bool suspect) {
  if (!suspect) return 0;
  std::fprintf(stderr, "%s: the result is SUSPECT (exit code 3): its residuals are inconsistent with the noise (see the "
                       "residual check)\n", command);
  return 3;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count) {
  std::vector<double> values;
  bool ok = true;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      ok = ok && used == item.size();
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || values.size() != count) {
    std::ostringstream msg;
    msg << flag << ": expected ";
    if (count == 3) {
      msg << "three comma-separated numbers like 1,0,0";
    } else {
      msg << count << " comma-separated numbers";
    }
    msg << "; found '" << text << "'";
    throw std::invalid_argument(msg.str());
  }
  return values;
}

Eigen::Vector3d parse_vector3(const std::string& text, const std::string& flag) {
  const std::vector<double> v = parse_numbers(text, flag, 3);
  return {v[0], v[1], v[2]};
}

void print_json(const io::Json& j) {
  const std::string s = io::dump(j);
  std::fwrite(s.data(), 1, s.size(), stdout);
  std::fflush(stdout);
}

Progress::Progress(std::string label, double total, bool quiet)
    : label_(std::move(label)), total_(total), enabled_(!quiet && ::isatty(STDERR_FILENO) == 1 && total > 0) {}

Progress::~Progress() { finish(); }

void Progress::update(double done) {
  if (!enabled_) return;
  const int percent = static_cast<int>(100.0 * done / total_);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  const int width = 40;
  const int filled = std::min(width, std::max(0, percent * width / 100));
  std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), percent);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  update(total_);
  std::fprintf(stderr, "\n");
}

}  // namespace imualign::cli
