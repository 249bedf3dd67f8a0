// imualign: command-line front end. Exit codes: 0 ok, 1 bad input or unsolvable data,
// 2 usage error (unknown flag, missing argument).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "command.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/version.hpp"

int main(int argc, char** argv) {
  CLI::App root{
      "imualign: alignment of MEMS IMUs (misalignment budget, rate-table calibration, correction, noise).\n"
      "Run 'imualign <command> --help' for a command's flags, units and an example."};
  root.require_subcommand(1, 1);
  root.set_version_flag("--version", imualign::kVersionString);
  std::vector<imualign::cli::Subcommand> commands = {
      imualign::cli::add_simulate(root),
      imualign::cli::add_calibrate(root),
      imualign::cli::add_apply(root),
      imualign::cli::add_budget(root),
      imualign::cli::add_impact(root),
      imualign::cli::add_allowable(root),
      imualign::cli::add_plan(root),
      imualign::cli::add_calibrate_accel(root),
      imualign::cli::add_field_calibrate(root),
      imualign::cli::add_segment(root),
      imualign::cli::add_report(root),
      imualign::cli::add_export(root),
      imualign::cli::add_combine(root),
      imualign::cli::add_allan(root),
  };
  imualign::cli::use_strict_numbers(root);
  imualign::cli::guard_unusual_gravity(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    root.exit(e);
    return 2;
  }
  for (auto& cmd : commands) {
    if (!cmd.app->parsed()) continue;
    const std::string name = cmd.app->get_name();
    try {
      return cmd.run();
    } catch (const imualign::InputError& e) {
      std::fprintf(stderr, "imualign %s: error: %s\n", name.c_str(), e.what());
    } catch (const imualign::GeometryError& e) {
      std::fprintf(stderr, "imualign %s: error: %s\n", name.c_str(), e.what());
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "imualign %s: error: %s\n", name.c_str(), e.what());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "imualign %s: error: %s\n", name.c_str(), e.what());
    }
    return 1;
  }
  return 2;
}
