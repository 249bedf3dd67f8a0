#pragma once
// Rate-table schedule files (JSON), see docs/formats.md:
// {
//   "format": "imualign-schedule", "version": 1,
//   "accel_dps2": 100, "settle_s": 1, "rest_s": 1,
//   "site": {"latitude_deg": 52.2, "R_enu_global_initial": [[1,0,0],[0,1,0],[0,0,1]]},
//   "steps": [ {"axis": "+x", "rate_dps": 100, "dwell_s": 10},
//              {"axis": [0, 0.7071067811865476, 0.7071067811865476], "rate_dps": -50, "dwell_s": 20} ]
// }
// "site" is optional (no Earth rate without it). An axis is "+x".."-z" or a unit vector.
#include <string>

#include "imualign/io/json.hpp"
#include "imualign/core/schedule.hpp"

namespace imualign::io {

sim::RateTableSchedule read_schedule_file(const std::string& path);
sim::RateTableSchedule schedule_from_json(const Json& j, const std::string& file);
Json schedule_to_json(const sim::RateTableSchedule& schedule);

}  // namespace imualign::io
