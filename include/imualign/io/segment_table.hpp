#pragma once
// The segment table (docs/formats.md, "Segment table"): what `imualign segment` writes and
// `imualign calibrate --method angle|rigid --segments-table` reads back after the user
// has edited it. One CSV row per segment of an IMU log:
//
//   # imualign-segments v1 log=session.csv (...)                  ('#' lines are comments)
//   index,kind,label,t_begin_s,t_end_s,samples,axis_x,axis_y,axis_z,angle_deg,
//   reference_axis_x,reference_axis_y,reference_axis_z,reference_angle_deg
//
// kind: static, rotation, constant-rate or motion. axis_* (unit vector, sensor frame) and
// angle_deg are what the gyro measured (bias removed); they are informational. The user
// fills the reference rotation of every rotation / constant-rate row: a unit axis in the
// reference frame (normalised on reading; any non-zero length accepted) and the angle in
// deg (encoder or turn count; sign with the axis by the right-hand rule). Rows of kind
// motion are ignored by the calibrations: relabel a rotation "motion" to leave it out.
//
// Reading checks, with file:line:column: the header's column names (kind, t_begin_s and
// t_end_s required, any other of the columns above optional, unknown names refused),
// field counts, the kind, every number, t_end_s not before t_begin_s, rows in time order and
// not overlapping (a row may start at the previous row's last sample), times inside the
// log (within 1/1000 of a sample step), at least one sample per row (3 for rotations), reference values only
// on rotation / constant-rate rows and, when require_reference is set, present on all of
// them. `samples` is recomputed from the times (edited times need not update it).
#include <cstddef>
#include <string>
#include <vector>

#include "imualign/core/segments.hpp"
#include "imualign/io/imu_log.hpp"

namespace imualign::io {

inline constexpr const char* kSegmentTableHeader =
    "index,kind,label,t_begin_s,t_end_s,samples,axis_x,axis_y,axis_z,angle_deg,reference_axis_x,reference_axis_y,"
    "reference_axis_z,reference_angle_deg";

// The table as text: times with 9 decimals, measured axis and angle with 6, reference axis
// and angle (written only when set: reference_angle_rad not NaN) with 9.
std::string format_segment_table(const std::vector<calib::MotionSegment>& segments, const std::string& log_path);

// Writes the table through AtomicFile ("-" is stdout).
void write_segment_table(const std::string& path, const std::vector<calib::MotionSegment>& segments,
                         const std::string& log_path);

struct SegmentTableReadOptions {
  bool require_reference = true;  // every rotation / constant-rate row must carry its reference angle
};

struct SegmentTable {
  std::string path;
  std::vector<calib::MotionSegment> segments;  // first/count/times/means from the log; axis/angle/reference from the table
  std::vector<std::size_t> line;               // file line of each row (for later messages)
};

// Throws InputError (file:line:column) for every malformed row (see above).
SegmentTable read_segment_table(const std::string& path, const ImuLog& log, const SegmentTableReadOptions& options = {});

}  // namespace imualign::io
