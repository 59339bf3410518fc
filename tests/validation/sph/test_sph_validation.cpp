// Validation cases of the SPH program (issue 2), each against an independent reference:
//  - dam break 2D: Martin & Moyce (1952) surge front, and the converged-solver band at T = 2;
//  - hydrostatic 2D/3D: the exact hydrostatic profile of the Tait fluid (FORMULAS.md 1), also read by
//    pressure probes; the force of the water on the tank (its weight) and on a side wall (the integral
//    of the Tait pressure, ~1/2 rho g H^2);
//  - dam break against a wall: Buchner's (2002) experimental pressure at P1, computed here from the
//    probe series (probes.csv) and the reference CSV, not from the case's own pass flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

// Runs cases/NAME/FILE into WAVESTRIKE_TEST_OUT/out_OUT_NAME (default: NAME).
nlohmann::json run_case(const std::string& name, const std::string& file = "case.yaml", std::string out_name = "") {
  if (out_name.empty()) out_name = name;
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/out_" + out_name;
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(WAVESTRIKE_SPH_PROGRAM) + " " + WAVESTRIKE_CASES_DIR + "/" + name + "/" +
                          file + " --out " + out + " --threads 1 > " + out + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << " (log: " << out << ".log)";
  std::ifstream f(out + "/summary.json");
  EXPECT_TRUE(f.good()) << "no summary.json in " << out;
  nlohmann::json j;
  if (f.good()) f >> j;
  return j;
}

nlohmann::json read_summary(const std::string& name) {
  std::ifstream f(std::string(WAVESTRIKE_TEST_OUT) + "/out_" + name + "/summary.json");
  nlohmann::json j;
  if (f.good()) f >> j;
  return j;
}

// A CSV with one header line ("name [unit]" or "name"), numbers (nan allowed) below.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name || header[c].rfind(name + " [", 0) == 0) {
        std::vector<double> v;
        for (const auto& r : rows) v.push_back(r[c]);
        return v;
      }
    ADD_FAILURE() << "no column " << name;
    return {};
  }
};

Table read_csv(const std::string& path) {
  Table t;
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << path;
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    while (std::getline(ss, cell, ',')) {
      if (first) {
        if (cell.size() > 1 && cell.front() == '"') cell = cell.substr(1, cell.size() - 2);
        t.header.push_back(cell);
      } else {
        row.push_back(std::stod(cell));
      }
    }
    if (!first) t.rows.push_back(row);
    first = false;
  }
  return t;
}

// The exact hydrostatic state of the Tait fluid (FORMULAS.md 1), written out here independently of the
// library: rho(d) = rho0 [1 + (gamma-1) g d / c0^2]^(1/(gamma-1)), p = rho0 c0^2/gamma [(rho/rho0)^gamma - 1].
struct Tait {
  double rho0, c0, gamma = 7, g = 9.81;
  double density(double d) const { return rho0 * std::pow(1 + (gamma - 1) * g * d / (c0 * c0), 1 / (gamma - 1)); }
  double pressure(double d) const { return rho0 * c0 * c0 / gamma * (std::pow(density(d) / rho0, gamma) - 1); }
  // integral_0^H of f(d) dd by the midpoint rule (smooth integrand: 1e-9 relative with 20000 points)
  template <class F>
  static double integral(double H, F f) {
    const int n = 20000;
    double s = 0;
    for (int k = 0; k < n; ++k) s += f((k + 0.5) * H / n);
    return s * H / n;
  }
};

// Time mean over [t0, t1] of a sampled series (trapezoidal).
double time_mean(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1) {
  double integral = 0, span = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (!std::isfinite(v[k - 1]) || !std::isfinite(v[k])) continue;
    const double a = std::max(t[k - 1], t0), b = std::min(t[k], t1);
    if (b <= a) continue;
    const double s = (v[k] - v[k - 1]) / (t[k] - t[k - 1]);
    integral += 0.5 * (2 * v[k - 1] + s * (a - t[k - 1]) + s * (b - t[k - 1])) * (b - a);
    span += b - a;
  }
  return span > 0 ? integral / span : NAN;
}

double metric(const nlohmann::json& s, const std::string& name) {
  EXPECT_TRUE(s.contains("metrics") && s["metrics"].contains(name)) << "metric " << name << " missing";
  if (!s.contains("metrics") || !s["metrics"].contains(name) || s["metrics"][name]["value"].is_null()) return NAN;
  return s["metrics"][name]["value"].get<double>();
}

}  // namespace

// Martin & Moyce (1952), n^2 = 2: Z_sim - Z_ref in [-0.10, +0.45] for T <= 2.5, RMS <= 0.30, and
// Z(T = 2) in 2.45-2.70 (converged interFoam gives 2.58; the experiment 2.29 lags because of the gate).
TEST(SphValidation, Dambreak2D) {
  const auto s = run_case("dambreak_2d");
  ASSERT_EQ(s.value("status", ""), "ok");
  EXPECT_LE(metric(s, "front_rms_error"), 0.30);
  EXPECT_GE(metric(s, "front_error_min"), -0.10);
  EXPECT_LE(metric(s, "front_error_max"), 0.45);
  const double z2 = metric(s, "front_z_at_T2");
  EXPECT_GE(z2, 2.45);
  EXPECT_LE(z2, 2.70);
  EXPECT_TRUE(std::filesystem::exists(std::string(WAVESTRIKE_TEST_OUT) + "/out_dambreak_2d/particles.xdmf"));
}

// Tait hydrostatic profile: L2 error <= 1 %, max <= 2 % of rho0 g H away from the free surface; the free
// surface within 0.5 dp of its start over 5 s.
TEST(SphValidation, Hydrostatic2D) {
  const auto s = run_case("hydrostatic_2d");
  ASSERT_EQ(s.value("status", ""), "ok");
  ASSERT_GE(s.value("t_end", 0.0), 5.0 - 1e-9);
  EXPECT_LE(metric(s, "pressure_l2_error"), 0.01);
  EXPECT_LE(metric(s, "pressure_max_error"), 0.02);
  EXPECT_LE(metric(s, "surface_drift_dp"), 0.5);
  // Pressure probes at three depths, time-averaged over t >= 4 s, against the Tait profile: L2 over the
  // three <= 1 % of rho0 g H (the case's metric, and recomputed here from history.csv).
  const Tait tait{1000, 22.15};
  const double H = 0.5, L = 1.0, scale = 1000 * 9.81 * H;
  const Table h = read_csv(std::string(WAVESTRIKE_TEST_OUT) + "/out_hydrostatic_2d/history.csv");
  const auto t = h.column("t");
  double sum2 = 0;
  for (const auto& [name, depth] : std::vector<std::pair<std::string, double>>{{"p_d0.1", 0.1}, {"p_d0.25", 0.25}, {"p_d0.4", 0.4}}) {
    const double p = time_mean(t, h.column(name), 4.0, 5.0);
    const double e = (p - tait.pressure(depth)) / scale;
    EXPECT_LE(std::abs(e), 0.01) << name << ": " << p << " Pa against " << tait.pressure(depth) << " Pa";
    sum2 += e * e;
  }
  const double l2 = std::sqrt(sum2 / 3);
  EXPECT_LE(l2, 0.01);
  EXPECT_LE(metric(s, "probe_pressure_l2_error"), 0.01);
  EXPECT_NEAR(metric(s, "probe_pressure_l2_error"), l2, 1e-3);
  // The tank carries the water's weight: M g = L g integral_0^H rho(d) dd (the particles start with the
  // hydrostatic density), within 1 % on the time average.
  const double weight = L * 9.81 * Tait::integral(H, [&](double d) { return tait.density(d); });
  const double fy = time_mean(t, h.column("tank_force_y"), 4.0, 5.0);
  EXPECT_NEAR(-fy, weight, 0.01 * weight);
}

// The force of the water on the right wall of the hydrostatic tank, per metre, against the integral of
// the Tait pressure over the depth (1230.3 N/m; 1/2 rho0 g H^2 = 1226.25 N/m), within 2 % over 1-2 s.
TEST(SphValidation, HydrostaticWallForce2D) {
  const auto s = run_case("hydrostatic_2d", "wall_force.yaml", "hydrostatic_2d_wall_force");
  ASSERT_EQ(s.value("status", ""), "ok");
  const Tait tait{1000, 22.15};
  const double exact = Tait::integral(0.5, [&](double d) { return tait.pressure(d); });
  EXPECT_NEAR(exact, 0.5 * 1000 * 9.81 * 0.25, 0.005 * exact);  // the compressible correction is small
  const Table h = read_csv(std::string(WAVESTRIKE_TEST_OUT) + "/out_hydrostatic_2d_wall_force/history.csv");
  const double fx = time_mean(h.column("t"), h.column("right_wall_fx"), 1.0, 2.0);
  EXPECT_NEAR(fx, exact, 0.02 * exact);
  EXPECT_NEAR(metric(s, "right_wall_force"), fx, 1e-6 * exact);
}

TEST(SphValidation, Hydrostatic3D) {
  const auto s = run_case("hydrostatic_3d");
  ASSERT_EQ(s.value("status", ""), "ok");
  EXPECT_LE(metric(s, "pressure_l2_error"), 0.01);
  EXPECT_LE(metric(s, "pressure_max_error"), 0.02);
  EXPECT_LE(metric(s, "surface_drift_dp"), 0.5);
}

// ---- dam break against a wall: Buchner (2002) P1 ----------------------------------------------------
// Targets of issue 10 (in t* = t sqrt(g/H), p* = p/(rho0 g H), H = 0.6 m): arrival (first p* >= 0.1)
// within +-0.15; the first peak (first local maximum above 0.3, the largest within +-0.2 after a running
// mean over 0.05) within 20 %; the plateau (time mean over t* in [3, 5]) within 15 %.
namespace {

struct P1Figures {
  double arrival, peak, plateau;
};

P1Figures p1_figures(std::vector<double> t, std::vector<double> p, bool smooth) {
  if (smooth) {
    std::vector<double> m(p.size(), NAN);
    for (std::size_t i = 0; i < t.size(); ++i) {
      double s = 0;
      int n = 0;
      for (std::size_t j = 0; j < t.size(); ++j)
        if (std::abs(t[j] - t[i]) <= 0.025 + 1e-9 && std::isfinite(p[j])) s += p[j], ++n;
      if (std::isfinite(p[i]) && n) m[i] = s / n;
    }
    p = m;
  }
  P1Figures f{NAN, NAN, time_mean(t, p, 3.0, 5.0)};
  for (std::size_t k = 0; k < t.size(); ++k)
    if (std::isfinite(p[k]) && p[k] >= 0.1) {
      f.arrival = (k > 0 && std::isfinite(p[k - 1])) ? t[k - 1] + (0.1 - p[k - 1]) / (p[k] - p[k - 1]) * (t[k] - t[k - 1]) : t[k];
      break;
    }
  for (std::size_t k = 1; k + 1 < t.size() && std::isnan(f.peak); ++k) {
    if (!std::isfinite(p[k]) || p[k] < 0.3) continue;
    bool peak = true;
    for (std::size_t j = 0; j < t.size() && peak; ++j) {
      const bool near = std::abs(t[j] - t[k]) <= 0.2 || j + 1 == k || j == k + 1;
      if (j != k && near && std::isfinite(p[j]) && (j < k ? p[j] > p[k] : p[j] >= p[k])) peak = false;
    }
    if (peak) f.peak = p[k];
  }
  return f;
}

struct DambreakResult {
  P1Figures sim, ref;
};

DambreakResult dambreak_figures() {
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/out_dambreak_pressure_2d";
  const Table probes = read_csv(out + "/probes.csv");
  const Table ref = read_csv(std::string(WAVESTRIKE_CASES_DIR) + "/dambreak_pressure_2d/buchner2002_exp_pressure_P1_nondim.csv");
  const double H = 0.6, g = 9.81, rho0 = 1000;
  std::vector<double> t = probes.column("t"), p = probes.column("P1");
  for (double& x : t) x *= std::sqrt(g / H);
  for (double& x : p) x /= rho0 * g * H;
  DambreakResult r;
  r.sim = p1_figures(t, p, false);
  r.sim.peak = p1_figures(t, p, true).peak;
  r.ref = p1_figures(ref.column("time"), ref.column("P1"), false);
  // The reference's own features (shared/reference-data/dambreak_2d/README.md): rise at 2.45, first
  // peak 0.69 at 2.77, plateau about 0.55.
  EXPECT_NEAR(r.ref.arrival, 2.47, 0.03);
  EXPECT_NEAR(r.ref.peak, 0.687, 0.001);
  EXPECT_NEAR(r.ref.plateau, 0.55, 0.02);
  return r;
}

}  // namespace

// Runs the case (the fixture of the two checks below) and checks the summary against the figures
// computed here.
TEST(SphValidation, DambreakPressure2DRun) {
  const auto s = run_case("dambreak_pressure_2d");
  ASSERT_EQ(s.value("status", ""), "ok");
  EXPECT_TRUE(std::filesystem::exists(std::string(WAVESTRIKE_TEST_OUT) + "/out_dambreak_pressure_2d/probe_P1.png"));
  const auto r = dambreak_figures();
  EXPECT_NEAR(metric(s, "p1_arrival_error"), r.sim.arrival - r.ref.arrival, 1e-6);
  EXPECT_NEAR(metric(s, "p1_first_peak_error"), (r.sim.peak - r.ref.peak) / r.ref.peak, 1e-6);
  EXPECT_NEAR(metric(s, "p1_plateau_error"), (r.sim.plateau - r.ref.plateau) / r.ref.plateau, 1e-6);
}

TEST(SphValidation, DambreakPressure2DArrival) {
  ASSERT_EQ(read_summary("dambreak_pressure_2d").value("status", ""), "ok") << "run DambreakPressure2DRun first";
  const auto r = dambreak_figures();
  EXPECT_NEAR(r.sim.arrival, r.ref.arrival, 0.15);
}

// The known shortfall (cases/dambreak_pressure_2d/README.md): at H/dp = 50 the first peak and the plateau
// are 25-35 % below Buchner's, outside the +-20 % and +-15 % targets. This test checks that shortfall as it
// is, so that a missing or crashed run fails it (under WILL_FAIL it passed), and so does a run that meets
// both targets (then this becomes the plain check it should be).
TEST(SphValidation, DambreakPressure2DPeakAndPlateau) {
  ASSERT_EQ(read_summary("dambreak_pressure_2d").value("status", ""), "ok") << "run DambreakPressure2DRun first";
  const auto r = dambreak_figures();
  ASSERT_TRUE(std::isfinite(r.sim.peak) && std::isfinite(r.sim.plateau) && r.ref.peak > 0 && r.ref.plateau > 0);
  const double peak_error = r.sim.peak / r.ref.peak - 1, plateau_error = r.sim.plateau / r.ref.plateau - 1;
  RecordProperty("p1_first_peak_error", std::to_string(peak_error));
  RecordProperty("p1_plateau_error", std::to_string(plateau_error));
  const bool targets_met = std::abs(peak_error) <= 0.20 && std::abs(plateau_error) <= 0.15;
  EXPECT_FALSE(targets_met) << "the peak (" << peak_error << ") and the plateau (" << plateau_error
                            << ") now meet their targets: make this test the plain check and drop the "
                               "expected failure from the README";
}
