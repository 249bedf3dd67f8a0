#include "imualign/noise/allan_file.hpp"

namespace imualign::noise {
namespace {

io::AllanFileTerm term(const NoiseTerm& t) { return {t.value, t.sigma, t.at_bound}; }

}  // namespace

io::AllanFileChannel allan_file_channel(const std::string& column, SensorKind sensor, const AllanCurve& curve,
                                        const std::optional<NoiseTerms>& terms, const std::string& terms_note,
                                        const SlopeReadouts& readouts) {
  io::AllanFileChannel c;
  c.column = column;
  c.sensor = sensor == SensorKind::kGyro ? imualign::SensorKind::kGyro : imualign::SensorKind::kAccelerometer;
  c.mean = curve.mean_rate;
  for (const AllanPoint& p : curve.points) {
    c.points.push_back({p.tau_s, p.m, p.n, p.alpha, std::string(p.noise_id), p.edf, p.dev, p.lo, p.hi});
  }
  if (terms) {
    c.terms = io::AllanFileTerms{term(terms->Q), term(terms->N), term(terms->B), term(terms->K), term(terms->R),
                                 terms->reduced_chi2, terms->points};
    c.readouts = io::AllanFileReadouts{readouts.N, readouts.B, readouts.K, readouts.tau_at_minimum_s};
  } else {
    c.terms_note = terms_note;
  }
  return c;
}

std::optional<io::AllanFileCrossing> allan_file_crossing(const std::optional<AveragingTime>& t) {
  if (!t) return std::nullopt;
  return io::AllanFileCrossing{t->tau_s, t->grid_tau_s, t->dev_at_grid};
}

}  // namespace imualign::noise
