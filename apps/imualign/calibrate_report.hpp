#pragma once
// Printing shared by the calibration commands (every method prints a TriadEstimate): matrices and
// vectors with their 1-sigma, and the comparison with a simulation's truth file.
#include <Eigen/Core>
#include <string>

#include "imualign/core/estimate.hpp"

namespace imualign::cli {

void print_matrix(const char* name, const Eigen::Matrix3d& m, const Eigen::Matrix3d* sigma, double scale, const char* unit);
void print_vector(const char* name, const Eigen::Vector3d& v, const Eigen::Vector3d& sigma, double scale, const char* labels);

// M, A, bias and the datasheet decomposition, each +/- 1 sigma (gyro: deg/s;
// accelerometer: m/s^2).
void print_estimate(const TriadEstimate& e);

// Estimate vs the truth JSON of a simulation (axis-to-frame, axis-to-axis, scale, bias).
void print_truth_comparison(const std::string& truth_path, const TriadEstimate& e);

}  // namespace imualign::cli
