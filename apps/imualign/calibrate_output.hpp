#pragma once
// Provenance digests and the atomic write of a calibration file (the method extras are
// built in the library: imualign/calib/calibration_extras.hpp).
#include <string>
#include <vector>

#include "imualign/calib/calibration_extras.hpp"
#include "imualign/core/estimate.hpp"
#include "imualign/io/calibration_file.hpp"

namespace imualign::cli {

using calib::accel_extras;
using calib::angle_rigid_extras;
using calib::field_extras;
using calib::rate_table_extras;

// Provenance inputs: (role, path) with the SHA-256 of each file's bytes.
std::vector<InputDigest> digest_inputs(const std::vector<std::pair<std::string, std::string>>& role_path);

// Writes the file atomically when path is not empty.
void write_calibration(const std::string& path, const io::Json& j);

}  // namespace imualign::cli
