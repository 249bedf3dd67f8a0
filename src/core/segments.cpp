#include "imualign/core/segments.hpp"

#include <stdexcept>
#include <string>

namespace imualign {

const char* segment_kind_name(SegmentKind k) {
  switch (k) {
    case SegmentKind::kStatic: return "static";
    case SegmentKind::kRotation: return "rotation";
    case SegmentKind::kConstantRate: return "constant-rate";
    case SegmentKind::kMotion: return "motion";
  }
  return "?";
}

SegmentKind parse_segment_kind(const std::string& name) {
  if (name == "static") return SegmentKind::kStatic;
  if (name == "rotation") return SegmentKind::kRotation;
  if (name == "constant-rate") return SegmentKind::kConstantRate;
  if (name == "motion") return SegmentKind::kMotion;
  throw std::invalid_argument("unknown segment kind '" + name + "'; expected static, rotation, constant-rate or motion");
}

}  // namespace imualign
