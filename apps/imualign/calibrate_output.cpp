#include "calibrate_output.hpp"

#include "imualign/io/atomic_file.hpp"
#include "imualign/io/sha256.hpp"

namespace imualign::cli {

std::vector<InputDigest> digest_inputs(const std::vector<std::pair<std::string, std::string>>& role_path) {
  std::vector<InputDigest> out;
  for (const auto& [role, path] : role_path) out.push_back({role, path, io::sha256_file_hex(path)});
  return out;
}

void write_calibration(const std::string& path, const io::Json& j) {
  if (!path.empty()) io::write_file_atomic(path, io::dump(j));
}

}  // namespace imualign::cli
