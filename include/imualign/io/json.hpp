#pragma once
// JSON helpers shared by every file format: parsing with line/column in errors, typed
// field access whose errors name the file and the JSON path ("steps[2].rate_dps"), and
// Eigen <-> JSON (matrices as arrays of rows).
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace imualign::io {

using Json = nlohmann::ordered_json;

// Parses text; errors give file:line:column and what the parser expected. This is the
// one JSON entry of the project (every reader comes through it): a key that appears twice
// in one object is refused with its line, column and path ("steps[2].rate_dps").
Json parse_json(std::string_view text, const std::string& file);
Json read_json_file(const std::string& path);
// Line and column (1-based) of the key at `path` ("gyro.segments[2].label", as JsonFields
// names paths) in JSON text; {0, 0} when the text has no such key. For messages about a key
// found in the parsed JSON (an unknown key) that should point into the file.
std::pair<std::size_t, std::size_t> json_key_location(std::string_view text, const std::string& path);

// Field access with clear errors. `where` is the JSON path of `object` for messages.
class JsonFields {
 public:
  JsonFields(const Json& object, std::string file, std::string where);
  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  Eigen::Vector3d vector3(const std::string& key) const;
  Eigen::Matrix3d matrix3(const std::string& key) const;
  bool boolean(const std::string& key) const;                   // true or false
  std::vector<std::string> strings(const std::string& key) const;  // an array of strings
  // A JSON integer (no fraction, no exponent: 3, not 3.0 or 3e0) in [lo, hi].
  long long integer(const std::string& key, long long lo, long long hi) const;
  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi) const;
  // Refuses (InputError naming the key's path and the accepted keys) any key of this
  // object that is not in `known`: a misspelt key must not silently leave a default.
  void only_keys(const std::vector<std::string>& known) const;
  // The keys of this object that are not in `known`, as paths ("site.altitude_m"): for the
  // formats that allow extensions, where the caller warns instead of refusing.
  std::vector<std::string> unknown_keys(const std::vector<std::string>& known) const;
  const Json& child(const std::string& key) const;
  std::string path(const std::string& key) const;  // "where.key"
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const Json& object_;
  std::string file_;
  std::string where_;
};

Json to_json(const Eigen::Matrix3d& m);
Json to_json(const Eigen::Vector3d& v);

// Pretty JSON text with a final newline. Throws std::invalid_argument (naming the JSON
// pointer) on a NaN or infinity instead of writing it: no non-finite number is ever written.
std::string dump(const Json& j);

// Checks the "format" and "version" fields: format must equal `format`, version must be in
// [1, max_version] and a JSON integer; returns the version.
int check_format(const Json& j, const std::string& file, const std::string& format, int max_version);

}  // namespace imualign::io
