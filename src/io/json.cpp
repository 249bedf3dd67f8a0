#include <Eigen/Dense>
#include "imualign/io/json.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "imualign/core/errors.hpp"
#include "imualign/io/atomic_file.hpp"

namespace imualign::io {

namespace {

// Walks JSON text that nlohmann has already accepted and refuses a key that appears twice
// in one object (nlohmann keeps one of them silently). Iterative, so deep nesting cannot
// overflow the stack; keys are compared after decoding escapes ("a" equals "\u0061").
// With `find`, stops at the key whose path is *find and stores its line and column in *at.
void refuse_duplicate_keys(std::string_view text, const std::string& file, const std::string* find = nullptr,
                           std::pair<std::size_t, std::size_t>* at = nullptr) {
  struct Frame {
    bool object = false;
    std::string component;  // how the parent names this value ("steps", "[2]")
    std::map<std::string, std::pair<std::size_t, std::size_t>> keys;  // key -> line, column
    std::size_t index = 0;  // arrays: index of the current element
    std::string key;        // objects: the current key
  };
  std::vector<Frame> stack;
  const auto path = [&](const std::string& last) {
    std::string p;
    for (std::size_t i = 1; i < stack.size(); ++i) p += stack[i].component;
    p += p.empty() ? last : "." + last;
    return p;
  };
  const auto child_name = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& top = stack.back();
    if (top.object) return stack.size() == 1 ? top.key : "." + top.key;
    return "[" + std::to_string(top.index) + "]";
  };
  bool expect_key = false;
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const std::size_t start = i, start_line = line, start_column = column;
      bool escaped = false;
      for (++i, ++column; i < text.size(); ++i, ++column) {
        if (escaped) {
          escaped = false;
        } else if (text[i] == '\\') {
          escaped = true;
        } else if (text[i] == '"') {
          break;
        }
      }
      if (expect_key && !stack.empty() && stack.back().object) {
        std::string_view raw = text.substr(start, i - start + 1);
        std::string key = raw.find('\\') == std::string_view::npos ? std::string(raw.substr(1, raw.size() - 2))
                                                                     : Json::parse(raw).get<std::string>();
        Frame& top = stack.back();
        const auto [it, inserted] = top.keys.emplace(key, std::make_pair(start_line, start_column));
        if (!inserted) {
          throw InputError(file, start_line, start_column,
                           "duplicate key '" + path(key) + "' (first at line " + std::to_string(it->second.first) +
                               ", column " + std::to_string(it->second.second) +
                               "): a key may appear only once in an object");
        }
        if (find != nullptr && path(key) == *find) {
          *at = {start_line, start_column};
          return;
        }
        top.key = std::move(key);
        expect_key = false;
      }
      ++column;
      continue;
    }
    if (c == '{' || c == '[') {
      Frame f;
      f.object = c == '{';
      f.component = child_name();
      stack.push_back(std::move(f));
      expect_key = c == '{';
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      expect_key = false;
    } else if (c == ',') {
      if (!stack.empty()) {
        if (stack.back().object) expect_key = true;
        else ++stack.back().index;
      }
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

}  // namespace

Json parse_json(std::string_view text, const std::string& file) {
  try {
    Json j = Json::parse(text.begin(), text.end());
    refuse_duplicate_keys(text, file);
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into line and column.
    std::size_t line = 1, column = 1;
    const std::size_t stop = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    for (std::size_t i = 0; i < stop; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) what = "empty file, expected a JSON object";
    throw InputError(file, line, column, "invalid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406: a number too large for a double.
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(file, 0, 0, "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

Json read_json_file(const std::string& path) { return parse_json(read_file(path), path); }

std::pair<std::size_t, std::size_t> json_key_location(std::string_view text, const std::string& path) {
  std::pair<std::size_t, std::size_t> at{0, 0};
  try {
    refuse_duplicate_keys(text, "", &path, &at);
  } catch (const std::exception&) {
    // Text that parse_json refuses has no key locations to give.
  }
  return at;
}

JsonFields::JsonFields(const Json& object, std::string file, std::string where)
    : object_(object), file_(std::move(file)), where_(std::move(where)) {
  if (!object_.is_object()) throw InputError(file_, 0, 0, (where_.empty() ? std::string("top level") : where_) + ": expected a JSON object");
}

std::string JsonFields::path(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }

void JsonFields::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_, 0, 0, path(key) + ": " + what);
}

bool JsonFields::has(const std::string& key) const { return object_.contains(key); }

const Json& JsonFields::child(const std::string& key) const {
  if (!object_.contains(key)) fail(key, "missing");
  return object_.at(key);
}

double JsonFields::number(const std::string& key) const {
  const Json& v = child(key);
  if (!v.is_number()) fail(key, "expected a number, found " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "expected a finite number");
  return d;
}

long long JsonFields::integer(const std::string& key, long long lo, long long hi) const {
  const Json& v = child(key);
  const std::string range = " from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (!v.is_number()) fail(key, "expected an integer" + range + ", found " + v.dump());
  if (v.is_number_float()) fail(key, "expected an integer" + range + " (no fraction or exponent), found " + v.dump());
  if (v.is_number_unsigned()) {
    const auto u = v.get<unsigned long long>();
    if (hi < 0 || u > static_cast<unsigned long long>(hi)) fail(key, "expected an integer" + range + ", found " + v.dump());
    return static_cast<long long>(u);
  }
  const auto i = v.get<long long>();
  if (i < lo || i > hi) fail(key, "expected an integer" + range + ", found " + v.dump());
  return i;
}

bool JsonFields::boolean(const std::string& key) const {
  const Json& v = child(key);
  if (!v.is_boolean()) fail(key, "expected true or false, found " + v.dump());
  return v.get<bool>();
}

std::vector<std::string> JsonFields::strings(const std::string& key) const {
  const Json& a = child(key);
  std::vector<std::string> out;
  if (!a.is_array()) fail(key, "expected an array of strings");
  for (const Json& s : a) {
    if (!s.is_string()) fail(key, "expected an array of strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

long long JsonFields::integer_or(const std::string& key, long long fallback, long long lo, long long hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

std::vector<std::string> JsonFields::unknown_keys(const std::vector<std::string>& known) const {
  std::vector<std::string> out;
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) out.push_back(path(it.key()));
  }
  return out;
}

void JsonFields::only_keys(const std::vector<std::string>& known) const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(it.key(), "unknown key; " + (where_.empty() ? std::string("the top level") : where_) + " takes " + list);
  }
}

double JsonFields::number_or(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

std::string JsonFields::string(const std::string& key) const {
  const Json& v = child(key);
  if (!v.is_string()) fail(key, "expected a string, found " + v.dump());
  return v.get<std::string>();
}

std::string JsonFields::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

Eigen::Vector3d JsonFields::vector3(const std::string& key) const {
  const Json& v = child(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<std::size_t>(i)].is_number()) fail(key, "expected an array of 3 numbers");
    out(i) = v[static_cast<std::size_t>(i)].get<double>();
  }
  if (!out.allFinite()) fail(key, "expected finite numbers");
  return out;
}

Eigen::Matrix3d JsonFields::matrix3(const std::string& key) const {
  const Json& v = child(key);
  const auto bad = [&] { fail(key, "expected a 3x3 matrix as an array of 3 rows of 3 numbers"); };
  if (!v.is_array() || v.size() != 3) bad();
  Eigen::Matrix3d out;
  for (std::size_t r = 0; r < 3; ++r) {
    if (!v[r].is_array() || v[r].size() != 3) bad();
    for (std::size_t c = 0; c < 3; ++c) {
      if (!v[r][c].is_number()) bad();
      out(static_cast<int>(r), static_cast<int>(c)) = v[r][c].get<double>();
    }
  }
  if (!out.allFinite()) bad();
  return out;
}

Json to_json(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

Json to_json(const Eigen::Vector3d& v) { return Json::array({v(0), v(1), v(2)}); }

namespace {

bool is_scalar_array(const Json& j) {
  if (!j.is_array()) return false;
  for (const auto& e : j) {
    if (e.is_structured()) return false;
  }
  return true;
}

// The last guard before any JSON is written (issue 12, item 3): a non-finite number would
// come out as `null` (or not at all); refuse it with where it is instead.
void check_finite_number(const Json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    throw std::invalid_argument("refusing to write a non-finite number (" + std::string(std::isnan(j.get<double>()) ? "nan" : "inf") +
                                ") at '" + (where.empty() ? std::string("/") : where) +
                                "' of the JSON output: a result overflowed or is undefined; nothing was written");
  }
}

// Pretty printer that keeps vectors and matrix rows on one line each.
void dump_into(const Json& j, int indent, std::string& out, const std::string& where) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string pad_in(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    std::size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
      out += pad_in + Json(it.key()).dump() + ": ";
      dump_into(it.value(), indent + 2, out, where + "/" + it.key());
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (j.is_array() && !is_scalar_array(j)) {
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad_in;
      dump_into(j[i], indent + 2, out, where + "/" + std::to_string(i));
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      check_finite_number(j[i], where + "/" + std::to_string(i));
      out += j[i].dump();
      if (i + 1 < j.size()) out += ", ";
    }
    out += "]";
  } else {
    check_finite_number(j, where);
    out += j.dump();
  }
}

}  // namespace

std::string dump(const Json& j) {
  std::string out;
  dump_into(j, 0, out, "");
  out += "\n";
  return out;
}

int check_format(const Json& j, const std::string& file, const std::string& format, int max_version) {
  const JsonFields f(j, file, "");
  const std::string got = f.string_or("format", "");
  if (got != format) {
    f.fail("format", "expected \"" + format + "\", found " + (got.empty() ? std::string("nothing") : "\"" + got + "\""));
  }
  const Json& v = f.child("version");
  if (!v.is_number_integer()) {
    f.fail("version", "expected an integer (this build reads versions 1 to " + std::to_string(max_version) + " of " + format +
                          "), found " + v.dump());
  }
  const bool in_range = v.is_number_unsigned() ? v.get<unsigned long long>() <= static_cast<unsigned long long>(max_version)
                                               : v.get<long long>() <= max_version;
  if (!in_range || v.get<long long>() < 1) {
    f.fail("version", "this build reads versions 1 to " + std::to_string(max_version) + " of " + format);
  }
  return static_cast<int>(v.get<long long>());
}

}  // namespace imualign::io
