#pragma once
// JSON form of a triad model and its decomposition, in the file units (deg, deg/s, ppm).
// Shared by the truth file of `simulate` and the calibration file of `calibrate`:
//   "M": [[..],[..],[..]], "A": [[..]..], "bias_dps": [bx, by, bz],
//   "decomposition": {"scale": [...], "scale_error_ppm": [...], "axis_to_axis_deg": {"xy","xz","yz"},
//                     "axis_to_frame_deg": {"x","y","z"}, "rotation_vector_deg": [...],
//                     "R_ortho_global": [[..]..], "phi_deg": [[..]..]}
#include <string>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/residual_check.hpp"
#include "imualign/core/sensor_model.hpp"
#include "imualign/io/json.hpp"

namespace imualign::io {

Json decomposition_to_json(const MisalignmentDecomposition& d);
// {"tested", "chi2", "dof", "p_value", "suspect", "summary"} (core/residual_check.hpp).
Json residual_check_to_json(const ResidualCheck& c);
// Writes M, A, bias_dps and decomposition into `out`.
void write_model(Json& out, const TriadModel& model);
// Reads M and bias_dps from an object (the top level of a truth or calibration file).
TriadModel read_model(const Json& j, const std::string& file);
// Reads M and bias_dps from a file that must be a truth file (format "imualign-truth",
// version 1) or a calibration file ("imualign-calibration", versions 1 to
// kModelCalibrationMaxVersion); anything else is refused by its format key.
inline constexpr int kModelCalibrationMaxVersion = 3;
TriadModel read_model_file(const std::string& path);

}  // namespace imualign::io
