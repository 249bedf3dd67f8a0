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

// Parses "a,b,c" into a 3-vector; throws std::invalid_argument naming the flag.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& flag);
// Parses exactly `count` comma-separated numbers; throws std::invalid_argument naming the flag.
std::vector<double> parse_numbers(const std::string& text, const std::string& flag, std::size_t count);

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
