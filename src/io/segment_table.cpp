#include "imualign/io/segment_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/csv.hpp"
#include "imualign/io/gyro_log.hpp"

namespace imualign::io {
namespace {

enum Column { kIndex, kKind, kLabel, kBegin, kEnd, kSamples, kAxisX, kAxisY, kAxisZ, kAngle, kRefX, kRefY, kRefZ, kRefAngle, kColumns };
constexpr std::array<const char*, kColumns> kNames = {
    "index",  "kind",   "label",     "t_begin_s",        "t_end_s",          "samples",          "axis_x",
    "axis_y", "axis_z", "angle_deg", "reference_axis_x", "reference_axis_y", "reference_axis_z", "reference_angle_deg"};

bool is_rotation(calib::SegmentKind k) { return k == calib::SegmentKind::kRotation || k == calib::SegmentKind::kConstantRate; }

// One data row: fields by column (empty view when the column is absent) and their 1-based
// character columns.
struct Row {
  const std::string& path;
  std::size_t line;
  std::array<std::string_view, kColumns> field{};
  std::array<std::size_t, kColumns> col{};
  bool present(int c) const { return !field[static_cast<std::size_t>(c)].empty(); }
  double number(int c) const {
    return parse_finite(field[static_cast<std::size_t>(c)], path, line, col[static_cast<std::size_t>(c)], kNames[static_cast<std::size_t>(c)]);
  }
  InputError error(int c, const std::string& what) const { return InputError(path, line, col[static_cast<std::size_t>(c)], what); }
};

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) throw std::invalid_argument("refusing to write a non-finite number to the segment table");
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << v;
  return s.str();
}

}  // namespace

std::string format_segment_table(const std::vector<calib::MotionSegment>& segments, const std::string& log_path) {
  std::ostringstream t;
  std::string shown_path;  // one comment line whatever the path holds (control bytes as \xNN)
  for (char ch : log_path) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      static const char* kHex = "0123456789abcdef";
      shown_path += std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
    } else {
      shown_path += ch;
    }
  }
  t << "# imualign-segments v1 log=" << shown_path
    << " (edit kind/label/reference_*: reference axis in the reference frame, reference angle in deg)\n";
  t << kSegmentTableHeader << '\n';
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto& s = segments[k];
    t << k + 1 << ',' << calib::segment_kind_name(s.kind) << ',' << s.label << ',' << fmt(s.t_begin_s, 9) << ','
      << fmt(s.t_end_s, 9) << ',' << s.count;
    for (int a = 0; a < 3; ++a) t << ',' << fmt(s.axis_sensor(a), 6);
    t << ',' << fmt(units::rad_to_deg(s.angle_rad), 6);
    if (std::isnan(s.reference_angle_rad)) {
      t << ",,,,";
    } else {
      for (int a = 0; a < 3; ++a) t << ',' << fmt(s.reference_axis(a), 9);
      t << ',' << fmt(units::rad_to_deg(s.reference_angle_rad), 9);
    }
    t << '\n';
  }
  return t.str();
}

void write_segment_table(const std::string& path, const std::vector<calib::MotionSegment>& segments,
                         const std::string& log_path) {
  write_file_atomic(path, format_segment_table(segments, log_path));
}

SegmentTable read_segment_table(const std::string& path, const ImuLog& log, const SegmentTableReadOptions& o) {
  if (log.t_s.size() < 3) throw std::invalid_argument("read_segment_table: the log has fewer than 3 samples");
  LineReader reader(path);
  SegmentTable table;
  table.path = path;
  std::string_view text;
  std::vector<std::string_view> fields;
  std::vector<std::size_t> offsets;
  std::array<int, kColumns> where{};  // column of the file holding each name, -1 absent
  where.fill(-1);
  std::size_t header_fields = 0;
  bool have_header = false;
  const double tol = 1e-3 * log.sample_interval_s;
  double previous_end = -std::numeric_limits<double>::infinity();
  std::size_t previous_line = 0;
  while (reader.next(text)) {
    const std::size_t ln = reader.line_number();
    if (!text.empty() && text.front() == '#' && !have_header) {
      check_text_format({std::string(text)}, path, {{"imualign-segments", 1}});
    }
    if (text.empty() || text.front() == '#') continue;
    split_fields(text, fields, offsets);
    if (!have_header) {
      have_header = true;
      header_fields = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto it = std::find(kNames.begin(), kNames.end(), fields[i]);
        if (it == kNames.end()) {
          throw InputError(path, ln, offsets[i] + 1,
                           "unknown column '" + printable(fields[i].substr(0, 40)) + "'; a segment table has the columns " +
                               kSegmentTableHeader);
        }
        const auto c = static_cast<std::size_t>(it - kNames.begin());
        if (where[c] >= 0) throw InputError(path, ln, offsets[i] + 1, "column '" + std::string(kNames[c]) + "' appears twice");
        where[c] = static_cast<int>(i);
      }
      for (int c : {kKind, kBegin, kEnd}) {
        if (where[static_cast<std::size_t>(c)] < 0) {
          throw InputError(path, ln, 0, std::string("the header has no column '") + kNames[static_cast<std::size_t>(c)] +
                                            "'; expected " + kSegmentTableHeader);
        }
      }
      continue;
    }
    if (fields.size() != header_fields) {
      std::ostringstream msg;
      msg << "expected " << header_fields << " comma-separated fields (as in the header), found " << fields.size();
      throw InputError(path, ln, 0, msg.str());
    }
    Row row{path, ln, {}, {}};
    for (std::size_t c = 0; c < kColumns; ++c) {
      if (where[c] < 0) continue;
      row.field[c] = fields[static_cast<std::size_t>(where[c])];
      row.col[c] = offsets[static_cast<std::size_t>(where[c])] + 1;
    }
    calib::MotionSegment s;
    try {
      s.kind = calib::parse_segment_kind(std::string(row.field[kKind]));
    } catch (const std::invalid_argument&) {
      throw row.error(kKind, "unknown segment kind '" + printable(row.field[kKind].substr(0, 40)) +
                                 "'; expected static, rotation, constant-rate or motion");
    }
    s.label = std::string(row.field[kLabel]);
    s.t_begin_s = row.number(kBegin);
    s.t_end_s = row.number(kEnd);
    // Integer columns (informative; the sample count is recomputed from the log).
    for (int c : {kIndex, kSamples}) {
      if (row.present(c)) {
        (void)parse_integer_field(row.field[static_cast<std::size_t>(c)], path, ln, row.col[static_cast<std::size_t>(c)],
                                  kNames[static_cast<std::size_t>(c)], 0, std::numeric_limits<long long>::max());
      }
    }
    std::ostringstream msg;
    msg.precision(12);
    if (s.t_end_s < s.t_begin_s) {
      msg << "t_end_s " << s.t_end_s << " is before t_begin_s " << s.t_begin_s << " (times out of order)";
      throw row.error(kEnd, msg.str());
    }
    if (s.t_begin_s < previous_end - tol) {
      msg << "t_begin_s " << s.t_begin_s << " is before the end of the previous row (line " << previous_line << ", t_end_s "
          << previous_end << "): rows overlap or are out of time order";
      throw row.error(kBegin, msg.str());
    }
    if (s.t_begin_s < log.t_s.front() - tol) {
      msg << "t_begin_s " << s.t_begin_s << " is before the log's first sample (t_s " << log.t_s.front() << " in " << log.path
          << "): is this the table of another log?";
      throw row.error(kBegin, msg.str());
    }
    if (s.t_end_s > log.t_s.back() + tol) {
      msg << "t_end_s " << s.t_end_s << " is after the log's last sample (t_s " << log.t_s.back() << " in " << log.path
          << "): is this the table of another log?";
      throw row.error(kEnd, msg.str());
    }
    const auto first = std::lower_bound(log.t_s.begin(), log.t_s.end(), s.t_begin_s - tol);
    const auto end = std::upper_bound(log.t_s.begin(), log.t_s.end(), s.t_end_s + tol);
    s.first = static_cast<std::size_t>(first - log.t_s.begin());
    s.count = end > first ? static_cast<std::size_t>(end - first) : 0;
    const std::size_t min_count = is_rotation(s.kind) ? 3 : 1;  // integrate_rotation needs 3
    if (s.count < min_count) {
      msg << "the row holds " << s.count << " samples of the log; a " << calib::segment_kind_name(s.kind) << " row needs at least "
          << min_count << " (widen t_begin_s .. t_end_s)";
      throw row.error(kBegin, msg.str());
    }
    s.t_begin_s = log.t_s[s.first];
    s.t_end_s = log.t_s[s.first + s.count - 1];
    for (std::size_t i = s.first; i < s.first + s.count; ++i) {
      s.mean_accel_m_s2 += log.accel_m_s2[i] / static_cast<double>(s.count);
      s.mean_gyro_rad_s += log.gyro_rad_s[i] / static_cast<double>(s.count);
    }
    for (int a = 0; a < 3; ++a) {
      if (row.present(kAxisX + a)) s.axis_sensor(a) = row.number(kAxisX + a);
    }
    if (row.present(kAngle)) s.angle_rad = units::deg_to_rad(row.number(kAngle));
    const int n_ref = row.present(kRefX) + row.present(kRefY) + row.present(kRefZ);
    const bool has_angle = row.present(kRefAngle);
    if (!is_rotation(s.kind) && (n_ref > 0 || has_angle)) {
      const int c = has_angle ? kRefAngle : (row.present(kRefX) ? kRefX : (row.present(kRefY) ? kRefY : kRefZ));
      throw row.error(c, std::string("a ") + calib::segment_kind_name(s.kind) +
                             " row has a reference rotation; only rotation and constant-rate rows take one (clear it, or "
                             "change the kind)");
    }
    if (is_rotation(s.kind) && (has_angle || n_ref > 0 || o.require_reference)) {
      if (!has_angle) {
        throw row.error(kRefAngle,
                        std::string(calib::segment_kind_name(s.kind)) +
                            " row without its reference angle: fill reference_angle_deg (deg, from the encoder or the turn "
                            "count) and reference_axis_x,y,z, or set the kind to motion to leave the row out");
      }
      if (n_ref < 3) {
        const int c = !row.present(kRefX) ? kRefX : (!row.present(kRefY) ? kRefY : kRefZ);
        throw row.error(c,
                        "reference axis incomplete: give all of reference_axis_x,y,z (a direction in the reference "
                        "frame, e.g. 1,0,0)");
      }
      const Eigen::Vector3d axis(row.number(kRefX), row.number(kRefY), row.number(kRefZ));
      if (!(axis.norm() > 1e-9)) throw row.error(kRefX, "reference axis (0, 0, 0) has no direction");
      s.reference_axis = axis.normalized();
      s.reference_angle_rad = units::deg_to_rad(row.number(kRefAngle));
    }
    table.segments.push_back(s);
    table.line.push_back(ln);
    previous_end = s.t_end_s;
    previous_line = ln;
  }
  if (!have_header) {
    throw InputError(path, reader.line_number() == 0 ? 1 : reader.line_number(), 0,
                     std::string("empty file: expected the header line '") + kSegmentTableHeader + "' and one row per segment");
  }
  if (table.segments.empty()) throw InputError(path, reader.line_number(), 0, "the segment table has no rows");
  return table;
}

}  // namespace imualign::io
