#include <Eigen/Dense>
#include "cli_util.hpp"

#include "imualign/io/gyro_log.hpp"
#include "imualign/io/number.hpp"

#include <unistd.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace imualign::cli {

void use_strict_numbers(CLI::App& root) {
  const CLI::Validator strict_float(
      [](std::string& text) {
        double v = 0.0;
        const io::NumberStatus s = io::read_number(text, v);
        return s == io::NumberStatus::kOk ? std::string() : io::describe_number_problem(s, text);
      },
      "", "strict number");
  const CLI::Validator strict_integer(
      [](std::string& text) {
        long long v = 0;
        const io::NumberStatus s = io::read_integer(text, std::numeric_limits<long long>::min(),
                                                    std::numeric_limits<long long>::max(), v);
        return s == io::NumberStatus::kOk ? std::string() : io::describe_number_problem(s, text);
      },
      "", "strict integer");
  for (CLI::App* sub : root.get_subcommands({})) {
    for (CLI::Option* opt : sub->get_options()) {
      // The type name carries the checks already added ("FLOAT:POSITIVE"): match its first word.
      const std::string type = opt->get_type_name();
      const std::string word = type.substr(0, type.find_first_of(": "));
      if (word == "FLOAT") opt->check(strict_float);
      if (word == "INT" || word == "UINT") opt->check(strict_integer);
    }
  }
}

void guard_unusual_gravity(CLI::App& root) {
  for (CLI::App* sub : root.get_subcommands({})) {
    CLI::Option* gravity = nullptr;
    try {
      gravity = sub->get_option("--gravity-m-s2");
    } catch (const CLI::OptionNotFound&) {
      continue;
    }
    CLI::Option* allow = sub->add_flag("--allow-unusual-gravity")
                             ->description("Accept a --gravity-m-s2 outside [9.7, 9.9] m/s^2 (a centrifuge, another planet)");
    sub->parse_complete_callback([gravity, allow] {
      if (gravity->count() == 0 || allow->count() > 0) return;
      const double g = gravity->as<double>();
      if (g >= kUsualGravityMin_m_s2 && g <= kUsualGravityMax_m_s2) return;
      std::ostringstream msg;
      msg << g << " m/s^2 is outside [" << kUsualGravityMin_m_s2 << ", " << kUsualGravityMax_m_s2
          << "], the gravity anywhere on Earth's surface";
      if (g > 90 && g < 110) msg << " (cm/s^2 or 10 x? about 9.8 m/s^2 is meant)";
      if (g > 0.9 && g < 1.1) msg << " (gravity in g? write it in m/s^2, about 9.8)";
      msg << "; give --allow-unusual-gravity if it is meant";
      throw CLI::ValidationError("--gravity-m-s2", msg.str());
    });
  }
}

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

std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count, bool inf_word) {
  std::vector<double> values;
  bool ok = true;
  std::stringstream ss(text);
  std::string item;
  std::string problem;
  while (std::getline(ss, item, ',')) {
    double v = 0.0;
    if (inf_word && item == "inf") {
      values.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    const io::NumberStatus status = io::read_number(item, v);  // the shared strict number reader
    if (status != io::NumberStatus::kOk) {
      if (ok) problem = io::describe_number_problem(status, item);
      ok = false;
    }
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') ok = false;  // getline drops an empty last item
  if (!ok || values.size() != count) {
    std::ostringstream msg;
    msg << flag << ": expected ";
    if (count == 3) {
      msg << "three comma-separated numbers like 1,0,0";
    } else {
      msg << count << " comma-separated numbers";
    }
    msg << "; found '" << io::printable(text.substr(0, 80)) << "'";
    if (!problem.empty()) msg << " (" << problem << ")";
    throw std::invalid_argument(msg.str());
  }
  return values;
}

Eigen::Vector3d parse_vector3(const std::string& text, const std::string& flag, bool inf_word) {
  const std::vector<double> v = parse_numbers(text, flag, 3, inf_word);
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
