#include <Eigen/Dense>
#include "imualign/io/gyro_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/csv.hpp"

namespace imualign::io {


// Reads "key=value" tokens from comment lines; returns NaN when the key is absent.
double log_metadata_value(const std::vector<std::string>& comments, std::string_view key) {
  for (const std::string& c : comments) {
    std::size_t pos = 0;
    while ((pos = c.find(key, pos)) != std::string::npos) {
      const bool starts_token = pos == 0 || c[pos - 1] == ' ' || c[pos - 1] == '#' || c[pos - 1] == '\t';
      const std::size_t v = pos + key.size();
      if (starts_token && v < c.size() && c[v] == '=') {
        double out = 0.0;
        const char* first = c.data() + v + 1;
        const auto res = std::from_chars(first, c.data() + c.size(), out);
        if (res.ec == std::errc() && std::isfinite(out)) return out;
      }
      pos = v;
    }
  }
  return std::nan("");
}

double median_step_checked(const std::string& path, const std::vector<double>& t_s, const std::vector<std::size_t>& line,
                           double max_gap_factor) {
  std::vector<double> dt(t_s.size() - 1);
  for (std::size_t i = 0; i + 1 < t_s.size(); ++i) dt[i] = t_s[i + 1] - t_s[i];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double step = sorted[sorted.size() / 2];
  if (max_gap_factor > 0) {
    for (std::size_t i = 0; i < dt.size(); ++i) {
      if (dt[i] > max_gap_factor * step) {
        std::ostringstream msg;
        msg << "column 't_s': gap in time of " << dt[i] << " s after t_s = " << t_s[i] << " (line " << line[i]
            << "); the nominal step is " << step << " s. Re-record, or split the log at the gap";
        throw InputError(path, line[i + 1], 0, msg.str());
      }
    }
  }
  return step;
}

std::string printable(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(ch);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out;
}

GyroLogLayout parse_gyro_header(std::string_view header, std::vector<std::string> comments, const std::string& file,
                                std::size_t line) {
  GyroLogLayout layout;
  layout.comments = std::move(comments);
  layout.header_line = line;
  std::vector<std::string_view> fields;
  std::vector<std::size_t> offsets;
  split_fields(header, fields, offsets);
  for (auto f : fields) {
    std::string name(f);
    // Trim spaces around names; names themselves must match exactly.
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    layout.columns.push_back(name);
  }
  const auto find = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(layout.columns.begin(), layout.columns.end(), name);
    return it == layout.columns.end() ? -1 : it - layout.columns.begin();
  };
  const auto missing = [&](const std::string& what) {
    std::ostringstream msg;
    msg << "header: " << what << "; expected a header like '" << kGyroHeaderExample
        << "' (rates in _dps or _rad_s), found '" << printable(header.substr(0, 120)) << "'";
    return InputError(file, line, 0, msg.str());
  };
  const std::ptrdiff_t t = find("t_s");
  if (t < 0) throw missing("missing column 't_s' (time in seconds)");
  layout.t_column = static_cast<std::size_t>(t);
  const char* axes[3] = {"x", "y", "z"};
  for (const auto& [suffix, unit] : {std::pair{std::string("_dps"), RateUnit::kDegPerSecond},
                                     std::pair{std::string("_rad_s"), RateUnit::kRadPerSecond}}) {
    int found = 0;
    for (int i = 0; i < 3; ++i) {
      const std::ptrdiff_t c = find(std::string("gyro_") + axes[i] + suffix);
      if (c >= 0) {
        layout.gyro_columns[static_cast<std::size_t>(i)] = static_cast<std::size_t>(c);
        ++found;
      }
    }
    if (found == 3) {
      layout.unit = unit;
      const double range_dps = log_metadata_value(layout.comments, "range_dps");
      if (std::isfinite(range_dps) && range_dps > 0) layout.range_rad_s = units::dps_to_rad_s(range_dps);
      return layout;
    }
    if (found > 0) {
      throw missing("only " + std::to_string(found) + " of the columns gyro_x" + suffix + ", gyro_y" + suffix +
                    ", gyro_z" + suffix + " present");
    }
  }
  throw missing("missing gyro columns 'gyro_x_dps', 'gyro_y_dps', 'gyro_z_dps'");
}

GyroLog read_gyro_log(const std::string& path, const GyroLogReadOptions& options) {
  LineReader reader(path);
  GyroLog log;
  log.path = path;
  std::string_view line;
  std::vector<std::string> comments;
  bool have_header = false;
  while (reader.next(line)) {
    if (!line.empty() && line[0] == '#') {
      comments.emplace_back(line);
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    log.layout = parse_gyro_header(line, std::move(comments), path, reader.line_number());
    have_header = true;
    break;
  }
  if (!have_header) {
    throw InputError(path, reader.line_number() + 1, 0,
                     "empty file: expected a header line '" + std::string(kGyroHeaderExample) + "' and data rows");
  }
  const GyroLogLayout& layout = log.layout;
  const double scale = layout.to_rad_s();
  std::vector<std::string_view> fields;
  std::vector<std::size_t> offsets;
  while (reader.next(line)) {
    const std::size_t ln = reader.line_number();
    if (line.empty()) {
      throw InputError(path, ln, 1, "empty line; expected " + std::to_string(layout.columns.size()) + " fields");
    }
    split_fields(line, fields, offsets);
    if (fields.size() != layout.columns.size()) {
      throw InputError(path, ln, 0,
                       "expected " + std::to_string(layout.columns.size()) + " comma-separated fields (as in the header), found " +
                           std::to_string(fields.size()) + " (a decimal comma or a truncated line?)");
    }
    const auto num = [&](std::size_t c) { return parse_finite(fields[c], path, ln, offsets[c] + 1, layout.columns[c]); };
    const double t = num(layout.t_column);
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) g(i) = num(layout.gyro_columns[static_cast<std::size_t>(i)]) * scale;
    if (!log.t_s.empty() && !(t > log.t_s.back())) {
      std::ostringstream msg;
      msg.precision(15);
      msg << "column 't_s': time must increase strictly; " << t << " follows " << log.t_s.back() << " (line "
          << log.line.back() << ")" << (t == log.t_s.back() ? " (repeated time stamp)" : " (time goes backwards)");
      throw InputError(path, ln, offsets[layout.t_column] + 1, msg.str());
    }
    log.t_s.push_back(t);
    log.rate_sensor_rad_s.push_back(g);
    log.line.push_back(ln);
  }
  if (log.t_s.size() < 2) {
    throw InputError(path, reader.line_number(), 0,
                     "the log has " + std::to_string(log.t_s.size()) + " data rows; at least 2 are needed");
  }
  log.sample_interval_s = median_step_checked(path, log.t_s, log.line, options.max_gap_factor);
  return log;
}

GyroLogWriter::GyroLogWriter(AtomicFile& out, RateUnit unit, const std::vector<std::string>& comments,
                             int rate_decimals, int time_decimals)
    : out_(out),
      scale_(unit == RateUnit::kDegPerSecond ? units::kDegPerRad : 1.0),
      rate_decimals_(rate_decimals),
      time_decimals_(time_decimals) {
  for (const std::string& c : comments) buffer_ += (c.empty() || c[0] != '#' ? "# " : "") + c + "\n";
  buffer_ += unit == RateUnit::kDegPerSecond ? "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n"
                                             : "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n";
}

GyroLogWriter::~GyroLogWriter() = default;

void GyroLogWriter::write(double t_s, const Eigen::Vector3d& rate_rad_s) {
  char line[200];
  char* p = format_fixed(line, t_s, time_decimals_);
  for (int i = 0; i < 3; ++i) {
    *p++ = ',';
    p = format_fixed(p, rate_rad_s(i) * scale_, rate_decimals_);
  }
  *p++ = '\n';
  buffer_.append(line, static_cast<std::size_t>(p - line));
  if (buffer_.size() > (1u << 20)) flush();
}

void GyroLogWriter::flush() {
  out_.write(buffer_);
  buffer_.clear();
}

}  // namespace imualign::io
