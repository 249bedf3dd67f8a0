#pragma once
// The noise results in the allan result file's structs (io/allan_json.hpp): the conversion
// lives here, with the types it converts, because io may not include noise headers.
#include <optional>
#include <string>

#include "imualign/io/allan_json.hpp"
#include "imualign/noise/allan.hpp"
#include "imualign/noise/averaging_time.hpp"
#include "imualign/noise/channel_csv.hpp"
#include "imualign/noise/noise_terms.hpp"

namespace imualign::noise {

// One channel: its curve, its fitted terms (or why there are none) and, with the terms, the
// slope readouts. All SI, as the noise functions give them.
io::AllanFileChannel allan_file_channel(const std::string& column, SensorKind sensor, const AllanCurve& curve,
                                        const std::optional<NoiseTerms>& terms, const std::string& terms_note,
                                        const SlopeReadouts& readouts);

std::optional<io::AllanFileCrossing> allan_file_crossing(const std::optional<AveragingTime>& t);

}  // namespace imualign::noise
