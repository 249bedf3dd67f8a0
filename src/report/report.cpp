#include "imualign/report/report.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/model_json.hpp"
#include "imualign/version.hpp"
#include "svg_plot.hpp"

namespace imualign::report {
namespace {

const char* kAxisColor[3] = {"#d62728", "#2ca02c", "#1f77b4"};
const char* kAxisName[3] = {"x", "y", "z"};
constexpr double kDegHPerRadS = units::kDegPerRad * units::kSecondsPerHour;

std::string css() {
  return "body{font-family:sans-serif;margin:24px;max-width:1100px;color:#222}"
         "h1{font-size:22px}h2{font-size:18px;border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:32px}"
         "table{border-collapse:collapse;margin:8px 0 16px 0;font-size:13px}"
         "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#f0f0f0}"
         "td.l,th.l{text-align:left}.pass{color:#1a7f1a;font-weight:bold}.fail{color:#c00;font-weight:bold}"
         ".note{color:#555;font-size:13px}code{font-size:12px}";
}

std::string matrix_table(const Eigen::Matrix3d& m, const std::string& caption, int digits = 9) {
  std::ostringstream o;
  o << "<table class=\"matrix\"><caption>" << escape(caption) << "</caption>";
  for (int i = 0; i < 3; ++i) {
    o << "<tr>";
    for (int j = 0; j < 3; ++j) o << "<td>" << fmt(m(i, j), digits) << "</td>";
    o << "</tr>";
  }
  o << "</table>\n";
  return o.str();
}

// ---- Allan ---------------------------------------------------------------------------

struct Asymptote {
  const char* name;
  double value;  // SI term value
  double (*dev)(double value, double tau);
};

std::vector<Asymptote> asymptotes(const NoiseTermValues& t) {
  return {{"Q", t.Q_rad, [](double v, double tau) { return std::sqrt(3.0) * v / tau; }},
          {"N", t.N_rad_rts, [](double v, double tau) { return v / std::sqrt(tau); }},
          {"B", t.B_rad_s, [](double v, double) { return std::sqrt(2.0 * std::log(2.0) / units::kPi) * v; }},
          {"K", t.K_rad_s_rts, [](double v, double tau) { return v * std::sqrt(tau / 3.0); }},
          {"R", t.R_rad_s2, [](double v, double tau) { return v * tau / std::sqrt(2.0); }}};
}

std::string allan_section(const std::vector<AllanChannel>& channels) {
  std::ostringstream o;
  o << "<h2 id=\"allan\">Allan deviation</h2>\n";
  std::vector<double> taus, devs;
  for (const AllanChannel& c : channels) {
    if (c.tau_s.size() != c.dev_rad_s.size() || (!c.lo_rad_s.empty() && c.lo_rad_s.size() != c.tau_s.size()) ||
        (!c.hi_rad_s.empty() && c.hi_rad_s.size() != c.tau_s.size())) {
      throw std::invalid_argument("Allan channel '" + c.label + "': tau_s, dev, lo and hi must have the same length");
    }
    taus.insert(taus.end(), c.tau_s.begin(), c.tau_s.end());
    for (std::size_t i = 0; i < c.dev_rad_s.size(); ++i) {
      devs.push_back(c.dev_rad_s[i] * kDegHPerRadS);
      if (!c.lo_rad_s.empty()) devs.push_back(c.lo_rad_s[i] * kDegHPerRadS);
      if (!c.hi_rad_s.empty()) devs.push_back(c.hi_rad_s[i] * kDegHPerRadS);
    }
  }
  SvgPlot plot("allan-plot", "Allan deviation (points with confidence bounds, fitted model, term asymptotes)",
               SvgPlot::fit_log(taus, "averaging time tau, s"), SvgPlot::fit_log(devs, "Allan deviation, deg/h"), 900, 520);
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const AllanChannel& c = channels[k];
    const std::string color = kAxisColor[k % 3];
    std::vector<double> dev(c.dev_rad_s.size()), lo, hi;
    for (std::size_t i = 0; i < dev.size(); ++i) dev[i] = c.dev_rad_s[i] * kDegHPerRadS;
    for (double v : c.lo_rad_s) lo.push_back(v * kDegHPerRadS);
    for (double v : c.hi_rad_s) hi.push_back(v * kDegHPerRadS);
    if (!lo.empty() && !hi.empty()) plot.error_bars(c.tau_s, lo, hi, color, "errorbars");
    plot.markers(c.tau_s, dev, color, "allan-points");
    plot.legend(c.label, color);
    if (c.terms && !c.tau_s.empty()) {
      const double t0 = *std::min_element(c.tau_s.begin(), c.tau_s.end());
      const double t1 = *std::max_element(c.tau_s.begin(), c.tau_s.end());
      std::vector<double> grid, model;
      for (int i = 0; i <= 120; ++i) {
        const double tau = t0 * std::pow(t1 / t0, i / 120.0);
        grid.push_back(tau);
        model.push_back(model_deviation(*c.terms, tau) * kDegHPerRadS);
      }
      plot.polyline(grid, model, color, "fit");
      for (const Asymptote& a : asymptotes(*c.terms)) {
        if (!(a.value > 0)) continue;
        std::vector<double> y;
        for (double tau : grid) y.push_back(a.dev(a.value, tau) * kDegHPerRadS);
        plot.polyline(grid, y, color, "asymptote asymptote-" + std::string(a.name), true, 1.0);
      }
    }
  }
  plot.legend("fitted model", "#555");
  plot.legend("term asymptotes", "#555", true);
  o << plot.str();

  bool any_terms = false;
  for (const auto& c : channels) any_terms = any_terms || c.terms.has_value();
  if (any_terms) {
    o << "<table id=\"noise-terms\"><caption>Fitted noise terms (IEEE Std 952)</caption><tr><th class=\"l\">channel</th>"
         "<th>Q, urad</th><th>ARW N, deg/sqrt(h)</th><th>bias instability B, deg/h</th>"
         "<th>RRW K, deg/h/sqrt(h)</th><th>rate ramp R, deg/h/h</th></tr>\n";
    for (const auto& c : channels) {
      if (!c.terms) continue;
      const NoiseTermValues& t = *c.terms;
      o << "<tr><td class=\"l\">" << escape(c.label) << "</td><td>" << fmt(t.Q_rad * 1e6) << "</td><td>"
        << fmt(units::rad_rts_to_deg_rthr(t.N_rad_rts)) << "</td><td>" << fmt(units::rad_s_to_deg_h(t.B_rad_s))
        << "</td><td>" << fmt(units::rad_s_rts_to_deg_h_rthr(t.K_rad_s_rts)) << "</td><td>"
        << fmt(t.R_rad_s2 * kDegHPerRadS * units::kSecondsPerHour) << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  return o.str();
}

// ---- Calibration ---------------------------------------------------------------------

std::string calibration_html(const CalibrationSection& c, const DatasheetLimits& limits) {
  std::ostringstream o;
  o << "<h2 id=\"calibration\">Calibration (" << escape(c.method) << ")</h2>\n"
    << "<p class=\"note\">Model: G = M &omega;<sub>global</sub> + b; correction &omega;<sub>global</sub> = A (G &minus; b), A = M<sup>-1</sup>.</p>\n";
  if (c.suspect) {
    o << "<p class=\"fail\">"
      << escape(c.check_summary.empty()
                    ? "SUSPECT: the residuals are inconsistent with the noise (chi-squared p-value below the limit)."
                    : c.check_summary)
      << "</p>\n";
  } else if (!c.check_summary.empty()) {
    o << "<p class=\"note\">Residual check: " << escape(c.check_summary) << "</p>\n";
  }
  o << matrix_table(c.M, "M (dimensionless)") << matrix_table(c.A, "A = M^-1 (dimensionless)");
  o << "<table><caption>Bias</caption><tr><th></th><th>x</th><th>y</th><th>z</th></tr><tr><td class=\"l\">b, deg/s</td>";
  for (int i = 0; i < 3; ++i) o << "<td>" << fmt(units::rad_s_to_dps(c.bias_rad_s(i)), 6) << "</td>";
  o << "</tr></table>\n";

  // Residuals per segment.
  if (!c.residuals.empty()) {
    std::vector<double> all;
    std::vector<std::pair<double, std::string>> cats;
    for (std::size_t k = 0; k < c.residuals.size(); ++k) {
      const auto& r = c.residuals[k];
      cats.emplace_back(static_cast<double>(k), r.label.empty() ? std::to_string(r.step + 1) : r.label);
      for (int i = 0; i < 3; ++i) {
        all.push_back((r.residual_rad_s(i) + r.sigma_rad_s(i)) * kDegHPerRadS);
        all.push_back((r.residual_rad_s(i) - r.sigma_rad_s(i)) * kDegHPerRadS);
      }
    }
    Axis x{-0.6, static_cast<double>(c.residuals.size()) - 0.4, false, "segment"};
    SvgPlot plot("residual-plot", "Residual of every segment, G_k - (M omega_k + b), with 1-sigma of the segment mean", x,
                 SvgPlot::fit_linear(all, "residual, deg/h", true), 900, 400);
    plot.categories(cats);
    plot.hline(0.0, "#888", "0", "zero");
    for (int i = 0; i < 3; ++i) {
      std::vector<double> xs, ys, lo, hi;
      for (std::size_t k = 0; k < c.residuals.size(); ++k) {
        const auto& r = c.residuals[k];
        xs.push_back(static_cast<double>(k) + (i - 1) * 0.18);
        ys.push_back(r.residual_rad_s(i) * kDegHPerRadS);
        lo.push_back((r.residual_rad_s(i) - r.sigma_rad_s(i)) * kDegHPerRadS);
        hi.push_back((r.residual_rad_s(i) + r.sigma_rad_s(i)) * kDegHPerRadS);
      }
      plot.error_bars(xs, lo, hi, kAxisColor[i], "errorbars");
      plot.markers(xs, ys, kAxisColor[i], "residual-points");
      plot.legend(std::string("gyro ") + kAxisName[i], kAxisColor[i]);
    }
    o << plot.str();
    o << "<table id=\"segments\"><caption>Segments</caption><tr><th class=\"l\">segment</th><th>used</th>";
    for (int i = 0; i < 3; ++i) o << "<th>residual " << kAxisName[i] << ", deg/h</th>";
    for (int i = 0; i < 3; ++i) o << "<th>1-sigma " << kAxisName[i] << ", deg/h</th>";
    o << "</tr>\n";
    for (const auto& r : c.residuals) {
      o << "<tr><td class=\"l\">" << escape(r.label) << "</td><td>" << (r.used ? "yes" : "no") << "</td>";
      for (int i = 0; i < 3; ++i) o << "<td>" << fmt(r.residual_rad_s(i) * kDegHPerRadS) << "</td>";
      for (int i = 0; i < 3; ++i) o << "<td>" << fmt(r.sigma_rad_s(i) * kDegHPerRadS) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
    if (c.dof > 0) {
      o << "<p class=\"note\">chi-squared per axis (dof " << c.dof << "): " << fmt(c.chi2(0)) << ", " << fmt(c.chi2(1))
        << ", " << fmt(c.chi2(2)) << "</p>\n";
    }
  }

  // Decomposed misalignment against the datasheet.
  const MisalignmentDecomposition& d = c.decomposition;
  struct Row {
    std::string name;
    double value_deg, sigma_deg;
    std::optional<double> limit_deg;
  };
  std::vector<Row> rows;
  const auto lim = [](const std::optional<double>& r) { return r ? std::optional<double>(units::rad_to_deg(*r)) : std::nullopt; };
  const char* pairs[3] = {"xy", "xz", "yz"};
  for (int i = 0; i < 3; ++i) {
    rows.push_back({std::string("axis-to-frame ") + kAxisName[i], units::rad_to_deg(d.axis_to_frame_rad(i)),
                    c.sigma ? units::rad_to_deg(c.sigma->axis_to_frame_rad(i)) : NAN, lim(limits.axis_to_frame_rad)});
  }
  for (int i = 0; i < 3; ++i) {
    rows.push_back({std::string("axis-to-axis ") + pairs[i], units::rad_to_deg(d.axis_to_axis_rad(i)),
                    c.sigma ? units::rad_to_deg(c.sigma->axis_to_axis_rad(i)) : NAN, lim(limits.axis_to_axis_rad)});
  }
  std::vector<double> vals;
  for (const Row& r : rows) {
    vals.push_back(std::abs(r.value_deg) + (std::isfinite(r.sigma_deg) ? r.sigma_deg : 0));
    if (r.limit_deg) vals.push_back(*r.limit_deg);
  }
  std::vector<std::pair<double, std::string>> cats;
  for (std::size_t k = 0; k < rows.size(); ++k) cats.emplace_back(static_cast<double>(k), rows[k].name);
  SvgPlot plot("misalignment-plot", "Decomposed misalignment |angle| with 1-sigma, against the datasheet limits",
               Axis{-0.6, static_cast<double>(rows.size()) - 0.4, false, "term"},
               SvgPlot::fit_linear(vals, "angle, deg", true), 900, 400);
  plot.categories(cats);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    const double x = static_cast<double>(k);
    const bool over = r.limit_deg && std::abs(r.value_deg) > *r.limit_deg;
    plot.bar(x - 0.3, x + 0.3, 0.0, std::abs(r.value_deg), over ? "#d62728" : (k < 3 ? "#4c72b0" : "#8172b2"), "misalignment-bar");
    if (std::isfinite(r.sigma_deg)) {
      plot.error_bars({x}, {std::abs(r.value_deg) - r.sigma_deg}, {std::abs(r.value_deg) + r.sigma_deg}, "#222", "errorbars");
    }
  }
  if (limits.axis_to_frame_rad) {
    plot.hline(units::rad_to_deg(*limits.axis_to_frame_rad), "#c00",
               "axis-to-frame limit " + fmt(units::rad_to_deg(*limits.axis_to_frame_rad)) + " deg", "limit");
  }
  if (limits.axis_to_axis_rad) {
    plot.hline(units::rad_to_deg(*limits.axis_to_axis_rad), "#e377c2",
               "axis-to-axis limit " + fmt(units::rad_to_deg(*limits.axis_to_axis_rad)) + " deg", "limit");
  }
  plot.legend("axis-to-frame", "#4c72b0");
  plot.legend("axis-to-axis", "#8172b2");
  plot.legend("over the limit", "#d62728");
  o << plot.str();
  o << "<table id=\"decomposition\"><caption>Misalignment (exact decomposition of M)</caption><tr><th class=\"l\">term</th>"
       "<th>value, deg</th><th>1-sigma, deg</th><th>datasheet limit, deg</th><th>verdict</th></tr>\n";
  for (const Row& r : rows) {
    o << "<tr><td class=\"l\">" << r.name << "</td><td>" << fmt(r.value_deg, 5) << "</td><td>" << fmt(r.sigma_deg, 3)
      << "</td><td>" << (r.limit_deg ? fmt(*r.limit_deg) : "-") << "</td><td>";
    if (r.limit_deg) {
      o << (std::abs(r.value_deg) <= *r.limit_deg ? "<span class=\"pass\">within</span>" : "<span class=\"fail\">exceeds</span>");
    } else {
      o << "-";
    }
    o << "</td></tr>\n";
  }
  for (int i = 0; i < 3; ++i) {
    o << "<tr><td class=\"l\">scale error " << kAxisName[i] << ", ppm</td><td>" << fmt((d.scale(i) - 1) * 1e6, 5)
      << "</td><td>" << (c.sigma ? fmt(c.sigma->scale(i) * 1e6, 3) : "n/a") << "</td><td>-</td><td>-</td></tr>\n";
  }
  o << "</table>\n";
  if (c.accel) {
    o << "<h3>Accelerometer</h3>" << matrix_table(c.accel->M, "M_accel (dimensionless)")
      << "<table><caption>Accelerometer bias</caption><tr><th></th><th>x</th><th>y</th><th>z</th></tr><tr><td class=\"l\">b, m/s^2</td>";
    for (int i = 0; i < 3; ++i) o << "<td>" << fmt(c.accel->b_m_s2(i), 6) << "</td>";
    o << "</tr></table>\n";
  }
  if (!c.notes.empty()) {
    o << "<ul class=\"note\">";
    for (const auto& n : c.notes) o << "<li>" << escape(n) << "</li>";
    o << "</ul>\n";
  }
  return o.str();
}

// ---- Budget --------------------------------------------------------------------------

std::string budget_html(const BudgetSection& b) {
  std::ostringstream o;
  o << "<h2 id=\"budget\">Installed misalignment budget (Monte Carlo, " << b.samples << " draws)</h2>\n";
  const double w = units::rad_to_deg(b.bin_width_rad);
  std::vector<double> counts, edges;
  std::size_t top = 0;
  for (auto n : b.any_gyro_counts) top = std::max(top, n);
  for (const auto& g : b.gyro_counts)
    for (auto n : g) top = std::max(top, n);
  const std::size_t bins = b.any_gyro_counts.size();
  const double total = b.samples > 0 ? static_cast<double>(b.samples) : 1.0;
  SvgPlot plot("budget-histogram", "Monte Carlo histogram of the installed misalignment (largest of the three gyros)",
               Axis{0.0, std::max(w * static_cast<double>(bins), 1e-9), false, "misalignment angle, deg"},
               Axis{0.0, static_cast<double>(top) / total * 100.0 * 1.1 + 1e-12, false, "share of draws per bin, %"}, 900, 400);
  for (std::size_t i = 0; i < bins; ++i) {
    plot.bar(w * static_cast<double>(i), w * static_cast<double>(i + 1), 0.0,
             static_cast<double>(b.any_gyro_counts[i]) / total * 100.0, "#9ecae1", "histogram-bar");
  }
  for (int g = 0; g < 3; ++g) {
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < b.gyro_counts[g].size(); ++i) {
      xs.push_back(w * (static_cast<double>(i) + 0.5));
      ys.push_back(static_cast<double>(b.gyro_counts[g][i]) / total * 100.0);
    }
    plot.polyline(xs, ys, kAxisColor[g], "gyro-histogram");
    plot.legend(std::string("gyro ") + kAxisName[g], kAxisColor[g]);
  }
  plot.legend("largest of three", "#9ecae1");
  for (const auto& [name, v] : b.any_gyro_percentiles_rad) plot.vline(units::rad_to_deg(v), "#444", name, "percentile");
  o << plot.str();
  o << "<table id=\"budget-table\"><caption>Per gyro, deg</caption><tr><th class=\"l\">gyro</th><th>worst case, deg</th><th>RSS (E1), deg</th></tr>\n";
  for (int g = 0; g < 3; ++g) {
    o << "<tr><td class=\"l\">" << kAxisName[g] << "</td><td>" << fmt(units::rad_to_deg(b.worst_case_rad[g]))
      << "</td><td>" << fmt(units::rad_to_deg(b.rss_rad[g])) << "</td></tr>\n";
  }
  o << "</table>\n<table><caption>Percentiles, largest of three gyros</caption><tr>";
  for (const auto& p : b.any_gyro_percentiles_rad) o << "<th>" << escape(p.first) << ", deg</th>";
  o << "</tr><tr>";
  for (const auto& p : b.any_gyro_percentiles_rad) o << "<td>" << fmt(units::rad_to_deg(p.second)) << "</td>";
  o << "</tr></table>\n<p class=\"note\">Article figure Psi_total (E1): " << fmt(units::rad_to_deg(b.psi_total_rad)) << " deg.</p>\n";
  return o.str();
}

std::vector<std::size_t> counts(const io::Json& j, const std::string& file, const std::string& where) {
  if (!j.is_array()) throw InputError(file, 0, 0, where + ": expected an array of counts");
  std::vector<std::size_t> out;
  for (const auto& v : j) out.push_back(v.get<std::size_t>());
  return out;
}

}  // namespace

double model_deviation(const NoiseTermValues& t, double tau_s) {
  const double var = 3.0 * t.Q_rad * t.Q_rad / (tau_s * tau_s) + t.N_rad_rts * t.N_rad_rts / tau_s +
                     2.0 * std::log(2.0) / units::kPi * t.B_rad_s * t.B_rad_s +
                     t.K_rad_s_rts * t.K_rad_s_rts * tau_s / 3.0 + t.R_rad_s2 * t.R_rad_s2 * tau_s * tau_s / 2.0;
  return std::sqrt(var);
}

std::string render_html(const ReportData& data) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(data.title)
    << "</title>\n<style>" << css() << "</style></head>\n<body>\n<h1>" << escape(data.title) << "</h1>\n"
    << "<p class=\"note\">Generated by " << kVersionString << ". Self-contained: no scripts, no external files.</p>\n<ul class=\"note\">";
  o << "<li>" << (data.allan.empty() ? "no Allan analysis given" : "<a href=\"#allan\">Allan deviation</a>") << "</li>";
  o << "<li>" << (data.calibration ? "<a href=\"#calibration\">calibration</a>" : "no calibration given") << "</li>";
  o << "<li>" << (data.budget ? "<a href=\"#budget\">misalignment budget</a>" : "no budget given") << "</li>";
  o << "<li><a href=\"#inputs\">inputs and their digests</a></li></ul>\n";
  if (!data.allan.empty()) o << allan_section(data.allan);
  if (data.calibration) o << calibration_html(*data.calibration, data.limits);
  if (data.budget) o << budget_html(*data.budget);
  o << "<h2 id=\"inputs\">Inputs</h2>\n<table id=\"inputs-table\"><tr><th class=\"l\">role</th><th class=\"l\">path</th><th class=\"l\">SHA-256</th></tr>\n";
  for (const auto& in : data.inputs) {
    o << "<tr><td class=\"l\">" << escape(in.role) << "</td><td class=\"l\">" << escape(in.path)
      << "</td><td class=\"l\"><code>" << escape(in.sha256) << "</code></td></tr>\n";
  }
  o << "</table>\n</body></html>\n";
  return o.str();
}

CalibrationSection calibration_section(const calib::RateTableResult& r) {
  CalibrationSection c;
  c.method = calib::method_name(r.method);
  c.M = r.model.M;
  c.A = r.A;
  c.bias_rad_s = r.model.b_rad_s;
  c.decomposition = r.decomposition;
  c.sigma = r.sigma_decomposition;
  c.residuals = r.residuals;
  c.chi2 = r.chi2;
  c.dof = r.dof;
  c.suspect = r.suspect;
  c.check_summary = r.check.summary;
  c.notes = r.notes;
  return c;
}

CalibrationSection calibration_section_from_json(const io::Json& j, const std::string& file) {
  const io::CalibrationFile cal = io::calibration_from_json(j, file);
  CalibrationSection c;
  c.method = cal.method;
  c.M = cal.model.M;
  c.A = cal.model.M.inverse();
  c.bias_rad_s = cal.model.b_rad_s;
  c.decomposition = decompose(cal.model.M);
  c.accel = cal.accel;
  const io::JsonFields f(j, file, "");
  if (f.has("sigma_decomposition")) {
    const io::JsonFields s(f.child("sigma_decomposition"), file, "sigma_decomposition");
    calib::DecompositionSigma sd;
    sd.scale = s.vector3("scale");
    const io::JsonFields aa(s.child("axis_to_axis_deg"), file, "sigma_decomposition.axis_to_axis_deg");
    sd.axis_to_axis_rad = Eigen::Vector3d(aa.number("xy"), aa.number("xz"), aa.number("yz")) * units::kRadPerDeg;
    const io::JsonFields af(s.child("axis_to_frame_deg"), file, "sigma_decomposition.axis_to_frame_deg");
    sd.axis_to_frame_rad = Eigen::Vector3d(af.number("x"), af.number("y"), af.number("z")) * units::kRadPerDeg;
    c.sigma = sd;
  }
  if (f.has("segments")) {
    const io::Json& segs = f.child("segments");
    for (std::size_t k = 0; k < segs.size(); ++k) {
      const std::string where = "segments[" + std::to_string(k) + "]";
      const io::JsonFields s(segs[k], file, where);
      calib::SegmentResidual r;
      r.step = static_cast<int>(s.number_or("step", static_cast<double>(k + 1))) - 1;
      r.label = s.string_or("label", "");
      r.residual_rad_s = s.vector3("residual_dps") * units::kRadPerDeg;
      r.sigma_rad_s = s.vector3("sigma_dps") * units::kRadPerDeg;
      r.used = !s.has("used") || segs[k]["used"].get<bool>();
      c.residuals.push_back(r);
    }
  }
  if (f.has("chi2") && j["chi2"].is_array()) c.chi2 = f.vector3("chi2");  // per axis; rigid writes one number
  if (j.contains("residual_check") && j["residual_check"].is_object() && j["residual_check"].contains("summary") &&
      j["residual_check"]["summary"].is_string()) {
    c.check_summary = j["residual_check"]["summary"].get<std::string>();
  }
  c.dof = static_cast<int>(f.number_or("dof", 0));
  c.suspect = j.contains("suspect") && j["suspect"].is_boolean() && j["suspect"].get<bool>();
  if (j.contains("notes") && j["notes"].is_array()) {
    for (const auto& n : j["notes"]) c.notes.push_back(n.is_string() ? n.get<std::string>() : n.dump());
  }
  return c;
}

BudgetSection budget_section(const design::MountBudget& m) {
  BudgetSection b;
  b.bin_width_rad = m.histogram_bin_width_rad;
  b.any_gyro_counts = m.any_gyro_total.histogram;
  for (int g = 0; g < 3; ++g) {
    b.gyro_counts[g] = m.gyro[g].total.histogram;
    b.worst_case_rad[g] = m.gyro[g].worst_case_rad;
    b.rss_rad[g] = m.gyro[g].rss_rad;
  }
  for (std::size_t i = 0; i < m.options.percentiles.size(); ++i) {
    std::ostringstream key;
    key << 'p' << m.options.percentiles[i];
    b.any_gyro_percentiles_rad.emplace_back(key.str(), m.any_gyro_total.percentile_rad[i]);
  }
  b.psi_total_rad = m.article.psi_total_rad;
  b.samples = m.options.samples;
  return b;
}

BudgetSection budget_section_from_json(const io::Json& j, const std::string& file) {
  io::check_format(j, file, "imualign-budget", 1);
  const io::JsonFields f(j, file, "");
  BudgetSection b;
  const io::JsonFields mc(f.child("monte_carlo"), file, "monte_carlo");
  b.bin_width_rad = units::deg_to_rad(mc.number("histogram_bin_width_deg"));
  b.samples = static_cast<std::size_t>(mc.number("samples"));
  const io::JsonFields any(f.child("any_gyro_total"), file, "any_gyro_total");
  b.any_gyro_counts = counts(any.child("histogram_counts"), file, "any_gyro_total.histogram_counts");
  for (const auto& [name, v] : any.child("percentiles_deg").items()) b.any_gyro_percentiles_rad.emplace_back(name, units::deg_to_rad(v.get<double>()));
  const io::JsonFields gyros(f.child("gyros"), file, "gyros");
  for (int g = 0; g < 3; ++g) {
    const io::JsonFields gf(gyros.child(kAxisName[g]), file, std::string("gyros.") + kAxisName[g]);
    b.worst_case_rad[g] = units::deg_to_rad(gf.number("worst_case_deg"));
    b.rss_rad[g] = units::deg_to_rad(gf.number("rss_deg"));
    const io::JsonFields t(gf.child("monte_carlo_total"), file, std::string("gyros.") + kAxisName[g] + ".monte_carlo_total");
    b.gyro_counts[g] = counts(t.child("histogram_counts"), file, "histogram_counts");
  }
  const io::JsonFields art(f.child("article"), file, "article");
  b.psi_total_rad = units::deg_to_rad(art.number("psi_total_deg"));
  return b;
}

std::vector<AllanChannel> allan_channels_from_json(const io::Json& j, const std::string& file) {
  io::check_format(j, file, "imualign-allan", 1);
  const io::JsonFields f(j, file, "");
  const std::string estimator = f.string("estimator");
  const io::Json& channels = f.child("channels");
  std::vector<AllanChannel> out;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const std::string where = "channels[" + std::to_string(k) + "]";
    const io::JsonFields c(channels[k], file, where);
    if (c.string_or("sensor", "gyro") != "gyro") continue;
    const std::string unit = c.string("deviation_unit");
    double to_si = 0.0;
    if (unit == "deg_h") {
      to_si = 1.0 / kDegHPerRadS;
    } else if (unit == "rad_s") {
      to_si = 1.0;
    } else {
      c.fail("deviation_unit", "expected deg_h or rad_s for a gyro rate deviation, found '" + unit + "'");
    }
    AllanChannel ch;
    ch.label = c.string_or("column", where);
    const io::Json& pts = c.child("points");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const io::JsonFields p(pts[i], file, where + ".points[" + std::to_string(i) + "]");
      ch.tau_s.push_back(p.number("tau_s"));
      ch.dev_rad_s.push_back(p.number(estimator + "_" + unit) * to_si);
      ch.lo_rad_s.push_back(p.number_or("lo_" + unit, 0.0) * to_si);
      ch.hi_rad_s.push_back(p.number_or("hi_" + unit, 0.0) * to_si);
    }
    // `imualign allan --no-intervals` writes lo = hi = 0 (not computed): no bounds to draw.
    if (std::all_of(ch.hi_rad_s.begin(), ch.hi_rad_s.end(), [](double v) { return v == 0.0; })) {
      ch.lo_rad_s.clear();
      ch.hi_rad_s.clear();
    }
    if (c.has("noise_terms") && channels[k]["noise_terms"].is_object()) {
      const io::JsonFields t(c.child("noise_terms"), file, where + ".noise_terms");
      const bool si = unit == "rad_s";
      const double deg = units::kDegPerRad, h = units::kSecondsPerHour;
      auto term = [&](const char* si_name, const char* display_name, double display_per_si) {
        const io::JsonFields v(t.child(si ? si_name : display_name), file, t.path(si ? si_name : display_name));
        return v.number("value") / (si ? 1.0 : display_per_si);
      };
      NoiseTermValues nt;
      nt.Q_rad = term("quantization_rad", "quantization_deg", deg);
      nt.N_rad_rts = term("arw_rad_rts", "arw_deg_rthr", deg * 60.0);
      nt.B_rad_s = term("bias_instability_rad_s", "bias_instability_deg_h", deg * h);
      nt.K_rad_s_rts = term("rrw_rad_s_rts", "rrw_deg_h_rthr", deg * h * 60.0);
      nt.R_rad_s2 = term("rate_ramp_rad_s2", "rate_ramp_deg_h2", deg * h * h);
      ch.terms = nt;
    }
    out.push_back(std::move(ch));
  }
  if (out.empty()) throw InputError(file, 0, 0, "channels: no gyro channel (the report plots gyro Allan deviations)");
  return out;
}

}  // namespace imualign::report
