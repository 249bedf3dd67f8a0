// Stable32 result tables (issue 3 item 2): PHASE.DAT (phase data) and the OCXO set
// (frequency data), every row: n, deviation, confidence bounds, noise type.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "imualign/noise/allan.hpp"
#include "imualign/noise/deviation.hpp"
#include "imualign/noise/edf.hpp"
#include "imualign/noise/noise_id.hpp"
#include "reference_data.hpp"

using namespace imualign::noise;
using noise_test::Stable32Row;

namespace {

struct Table {
  std::string file;
  Estimator e;
};

const std::vector<Table> kPhaseAll = {
    {"allan/phasedat/phase_dat_adev.txt", Estimator::kAdev},   {"allan/phasedat/phase_dat_oadev.txt", Estimator::kOadev},
    {"allan/phasedat/phase_dat_mdev.txt", Estimator::kMdev},   {"allan/phasedat/phase_dat_hdev.txt", Estimator::kHdev},
    {"allan/phasedat/phase_dat_ohdev.txt", Estimator::kOhdev}, {"allan/phasedat/phase_dat_tdev.txt", Estimator::kTdev},
    {"allan/phasedat/phase_dat_totdev.txt", Estimator::kTotdev},
};
const std::vector<Table> kPhaseOctave = {
    {"allan/phasedat/phase_dat_adev_octave.txt", Estimator::kAdev},
    {"allan/phasedat/phase_dat_oadev_octave.txt", Estimator::kOadev},
    {"allan/phasedat/phase_dat_mdev_octave.txt", Estimator::kMdev},
    {"allan/phasedat/phase_dat_hdev_octave.txt", Estimator::kHdev},
    {"allan/phasedat/phase_dat_ohdev_octave.txt", Estimator::kOhdev},
    {"allan/phasedat/phase_dat_tdev_octave.txt", Estimator::kTdev},
    {"allan/phasedat/phase_dat_totdev_octave.txt", Estimator::kTotdev},
};
const std::vector<Table> kOcxoAll = {
    {"allan/ocxo/stable32_adev_alltau.txt", Estimator::kAdev},   {"allan/ocxo/stable32_oadev_alltau.txt", Estimator::kOadev},
    {"allan/ocxo/stable32_mdev_alltau.txt", Estimator::kMdev},   {"allan/ocxo/stable32_hdev_alltau.txt", Estimator::kHdev},
    {"allan/ocxo/stable32_ohdev_alltau.txt", Estimator::kOhdev}, {"allan/ocxo/stable32_tdev_alltau.txt", Estimator::kTdev},
    {"allan/ocxo/stable32_totdev_alltau.txt", Estimator::kTotdev},
};
const std::vector<Table> kOcxoOctave = {
    {"allan/ocxo/adev_octave.txt", Estimator::kAdev},   {"allan/ocxo/oadev_octave.txt", Estimator::kOadev},
    {"allan/ocxo/mdev_octave.txt", Estimator::kMdev},   {"allan/ocxo/hdev_octave.txt", Estimator::kHdev},
    {"allan/ocxo/ohdev_octave.txt", Estimator::kOhdev}, {"allan/ocxo/tdev_octave.txt", Estimator::kTdev},
    {"allan/ocxo/totdev_octave.txt", Estimator::kTotdev},
};

struct Dataset {
  PhaseSeries phase;
  DataType type;
};

Dataset phase_dat() {
  return {make_phase(noise_test::read_column("allan/phasedat/PHASE.DAT"), DataType::kAngle, 1.0), DataType::kAngle};
}

Dataset ocxo() {
  std::vector<double> f = noise_test::read_column("allan/ocxo/ocxo_frequency.txt");
  for (double& v : f) v = (v - 1e7) / 1e7;  // fractional frequency, as allantools normalises it
  return {make_phase(f, DataType::kRate, 1.0), DataType::kRate};
}

std::vector<RawDeviation> at_rows(const Dataset& d, Estimator e, const std::vector<Stable32Row>& rows) {
  std::vector<long long> ms;
  for (const auto& r : rows) ms.push_back(r.m);
  return compute_deviations(d.phase, e, ms);
}

// Stable32 prints 5 significant digits: 1e-4 relative is the resolution of the tables.
// With `bias`, TOTDEV is corrected for Stable32's alpha of the row (its octave runs do that).
void expect_rows(const Dataset& d, const std::vector<Table>& tables, double dev_tol, bool bias = false) {
  for (const auto& t : tables) {
    const auto rows = noise_test::read_stable32(t.file);
    ASSERT_FALSE(rows.empty()) << t.file;
    const auto got = at_rows(d, t.e, rows);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      double dev = got[i].dev;
      if (bias && t.e == Estimator::kTotdev) dev /= std::sqrt(totvar_bias(rows[i].alpha, rows[i].m, d.phase.size - 1));
      EXPECT_EQ(got[i].n, rows[i].n) << t.file << " m=" << rows[i].m;
      EXPECT_NEAR(got[i].tau_s, rows[i].tau_s, 1e-4 * rows[i].tau_s) << t.file;
      EXPECT_NEAR(dev / rows[i].dev, 1.0, dev_tol) << t.file << " m=" << rows[i].m;
    }
  }
}

// Bounds with Stable32's alpha, compared as bound/deviation so that the comparison tests the
// EDF and chi-squared part alone (see the OCXO note below).
void expect_bounds(const Dataset& d, const std::vector<Table>& tables, int& rows_total, int& alpha_equal) {
  for (const auto& t : tables) {
    const auto rows = noise_test::read_stable32(t.file);
    int checked = 0;  // a table without bounds must not pass silently (issue 18)
    for (const auto& r : rows) {
      if (r.lo <= 0 || r.hi <= 0) continue;
      ++checked;
      const double edf = equivalent_dof(t.e, {r.alpha, r.m, d.phase.size});
      const Interval ci = confidence_interval(1.0, edf, 0.683);
      EXPECT_NEAR(ci.lo / (r.lo / r.dev), 1.0, 1e-3) << t.file << " m=" << r.m << " alpha=" << r.alpha << " edf=" << edf;
      EXPECT_NEAR(ci.hi / (r.hi / r.dev), 1.0, 1e-3) << t.file << " m=" << r.m << " alpha=" << r.alpha << " edf=" << edf;
      const NoiseId id = identify_noise(d.phase, d.type, t.e, r.m);
      ++rows_total;
      if (id.alpha == r.alpha) {
        ++alpha_equal;
      } else {
        std::printf("  noise id differs: %s m=%lld Stable32 %d, ours %d (%s)\n", t.file.c_str(), r.m, r.alpha, id.alpha,
                    std::string(id.method).c_str());
      }
    }
    EXPECT_GT(checked, 0) << t.file << ": no row with bounds";
  }
}

}  // namespace

TEST(Stable32, PhaseDat_every_row_of_every_table) {
  REQUIRE_SHARED("allan/phasedat/PHASE.DAT");
  const Dataset d = phase_dat();
  ASSERT_EQ(d.phase.size, 1001);
  expect_rows(d, kPhaseAll, 1e-4);
  expect_rows(d, kPhaseOctave, 1e-4);
}

TEST(Stable32, Ocxo_every_row_of_the_all_tau_tables) {
  REQUIRE_SHARED("allan/ocxo/ocxo_frequency.txt");
  const Dataset d = ocxo();
  ASSERT_EQ(d.phase.size, 19983);
  expect_rows(d, kOcxoAll, 1e-4);
}

// The OCXO octave tables were computed by Stable32 from the file normalised to ~1.0
// ("ocxo_frequency.001", average 1.000000e+00), the all-tau tables from (f - 1e7)/1e7
// (".003"). Stable32 lost digits on the former: its OADEV and ADEV must be identical at
// m = 1 (same terms) but its octave tables give 7.6143e-11 and 7.6106e-11. The ADEV octave
// table equals the all-tau one to the last digit; the other octave deviations are 4e-4 to
// 1.7e-3 above. So the octave rows are checked for n exactly and for the deviation within
// 2e-3, and their bounds as ratios to the deviation (which removes that offset). Their TOTDEV
// rows carry Stable32's bias correction for flicker and random-walk rate noise (0.3 % to
// 1.2 % at m = 256..1024), which is applied here from the row's alpha.
TEST(Stable32, Ocxo_octave_rows) {
  REQUIRE_SHARED("allan/ocxo/ocxo_frequency.txt");
  const Dataset d = ocxo();
  expect_rows(d, kOcxoOctave, 2e-3, true);
}

TEST(Stable32, Totdev_bias_correction_in_the_automatic_curve) {
  REQUIRE_SHARED("allan/ocxo/ocxo_frequency.txt");
  const Dataset d = ocxo();
  AllanOptions o;
  o.estimator = Estimator::kTotdev;
  o.totdev_bias_correction = true;
  const AllanCurve c = allan(d.phase, d.type, o);
  const auto rows = noise_test::read_stable32("allan/ocxo/totdev_octave.txt");
  ASSERT_EQ(c.points.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(c.points[i].alpha, rows[i].alpha) << "m=" << rows[i].m;
    EXPECT_NEAR(c.points[i].dev / rows[i].dev, 1.0, 2e-3) << "m=" << rows[i].m;
  }
}

TEST(Stable32, Confidence_bounds_and_noise_type_on_octave_rows) {
  REQUIRE_SHARED("allan/ocxo/ocxo_frequency.txt");
  REQUIRE_SHARED("allan/phasedat/PHASE.DAT");
  int total = 0, equal = 0;
  expect_bounds(phase_dat(), kPhaseOctave, total, equal);
  expect_bounds(ocxo(), kOcxoOctave, total, equal);
  std::printf("noise type equal to Stable32 on %d of %d octave rows\n", equal, total);
  EXPECT_EQ(total, 147);  // the rows with bounds in the 14 octave tables (56 PHASE.DAT + 91 OCXO)
  EXPECT_GE(equal, 0.95 * total);
}

TEST(Stable32, Automatic_bounds_follow_the_identified_noise) {
  REQUIRE_SHARED("allan/phasedat/PHASE.DAT");
  const Dataset d = phase_dat();
  AllanOptions o;
  const AllanCurve c = allan(d.phase, d.type, o);
  const auto rows = noise_test::read_stable32("allan/phasedat/phase_dat_oadev_octave.txt");
  ASSERT_EQ(c.points.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(c.points[i].m, rows[i].m);
    EXPECT_NEAR(c.points[i].lo / rows[i].lo, 1.0, 1e-3) << "m=" << rows[i].m;
    EXPECT_NEAR(c.points[i].hi / rows[i].hi, 1.0, 1e-3) << "m=" << rows[i].m;
  }
}
