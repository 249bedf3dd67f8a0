#pragma once
// Small helpers shared by the subcommands: vector flags, JSON/text output, progress bar.
#include <Eigen/Core>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "imualign/io/json.hpp"

namespace imualign::cli {

// Parses "a,b,c" into a 3-vector with the shared strict number reader (io/number.hpp);
// throws std::invalid_argument naming the flag. inf_word: the word "inf" is also taken,
// as +infinity (for limits where it means "no limit"); nothing else non-finite is.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& flag, bool inf_word = false);
// Parses exactly `count` comma-separated numbers, as above.
std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count,
                                  bool inf_word = false);

// Makes every number flag of every subcommand go through the shared strict number reader
// (io/number.hpp): a FLOAT option refuses '+1', hex, nan, inf, a decimal comma and 1e400;
// an INT option refuses hex, octal-looking text, 1e3 and values beyond long long. Called
// once by main() after the subcommands are added.
void use_strict_numbers(CLI::App& root);

// Every subcommand with --gravity-m-s2 gets --allow-unusual-gravity; a gravity outside
// [kUsualGravityMin_m_s2, kUsualGravityMax_m_s2] (every place on Earth's surface) is a
// usage error (exit 2) without it: 98.1 or 0.981 is a unit slip, not a site. Called once
// by main() after the subcommands are added.
inline constexpr double kUsualGravityMin_m_s2 = 9.7;
inline constexpr double kUsualGravityMax_m_s2 = 9.9;
void guard_unusual_gravity(CLI::App& root);

// --suspect-p-value (threshold of the residual check, docs/trust.md), shared by the calibrations.
void add_suspect_p_value_option(CLI::App* app, double& p_value);
// The exit code of a calibration that has written its result: 3 with a line on stderr
// when the result is suspect, 0 otherwise.
int suspect_exit_code(const char* command, bool suspect);

// Writes JSON to stdout (pretty, newline-terminated).
void print_json(const io::Json& j);

// A progress bar on stderr, drawn only when stderr is a terminal and not quiet.
class Progress {
 public:
  Progress(std::string label, double total, bool quiet);
  ~Progress();
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  int last_percent_ = -1;
  bool finished_ = false;
};

}  // namespace imualign::cli
