// Probes through the real wavestrike-sph program (sph/README.md, "Probes"): the probe columns of
// history.csv, probes.csv at a probe's own (shorter) interval with rows exactly on its sample times,
// every-step probes, history values equal to the samples at the same time, a probe metric in
// summary.json, and a restart that continues the probe series (to the digits written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string program() {
  const char* e = std::getenv("WAVESTRIKE_SPH_EXE");
  return e && *e ? e : WAVESTRIKE_SPH_EXE_DEFAULT;
}

const char* kCase = R"(name: probe_output
dimension: 2
time: {end: 0.01, output_interval: 0.002, restart_interval: 0.004}
fluid: {density: 1000, sound_speed: 15.0, gravity: [0, -9.81]}
numerics: {particle_spacing: 0.004}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.06, 0.1]}
  walls:
    - tank: {min: [0, 0], max: [0.2, 0.15], layers: 3}
      name: tank
probes:
  - {name: p, type: pressure, position: [0.03, 0.05], interval: 0.0005}
  - {name: f, type: force, wall: tank, component: y}
  - {name: u, type: velocity, position: [0.05, 0.02], component: x, every_step: true}
metrics:
  - {name: p_max, probe: p, kind: max}
)";

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const std::string& path) {
  Csv c;
  std::ifstream f(path);
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> row;
    while (std::getline(ss, cell, ',')) {
      if (first)
        c.header.push_back(cell);
      else
        row.push_back(std::stod(cell));
    }
    if (!first) c.rows.push_back(row);
    first = false;
  }
  return c;
}

int run(const std::string& args) {
  const int status = std::system((program() + " " + args + " --threads 1 --no-plots > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ProbeOutput, HistoryColumnsProbesCsvAndMetric) {
  const std::string dir = std::string(WAVESTRIKE_TEST_OUT) + "/probe_output";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/case.yaml") << kCase; }
  ASSERT_EQ(run(dir + "/case.yaml --out " + dir + "/out"), 0);

  const Csv h = read_csv(dir + "/out/history.csv");
  ASSERT_GE(h.header.size(), 3u);
  EXPECT_EQ(h.header[h.header.size() - 3], "p [Pa]");
  EXPECT_EQ(h.header[h.header.size() - 2], "f [N/m]");
  EXPECT_EQ(h.header[h.header.size() - 1], "u [m/s]");
  ASSERT_EQ(h.rows.size(), 6u);  // t = 0, 0.002, ..., 0.01

  // probes.csv: a row at every sample time of p (every 0.0005 s, exactly) and of u (every step).
  const Csv p = read_csv(dir + "/out/probes.csv");
  ASSERT_EQ(p.header.size(), 4u);
  EXPECT_EQ(p.header[0], "t [s]");
  std::vector<double> t;
  for (const auto& r : p.rows) t.push_back(r[0]);
  for (int k = 0; k <= 20; ++k) {
    bool found = false;
    for (double x : t) found = found || std::abs(x - 0.0005 * k) < 1e-12;
    EXPECT_TRUE(found) << "no probes.csv row at t = " << 0.0005 * k;
  }
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir + "/out/summary.json"));
  EXPECT_EQ(static_cast<long>(p.rows.size()), s["steps"].get<long>() + 1);  // every step, and t = 0

  // The history rows hold the probe values at their time, the same as probes.csv.
  for (const auto& hr : h.rows)
    for (const auto& pr : p.rows) {
      if (std::abs(pr[0] - hr[0]) >= 1e-12) continue;
      for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(hr[hr.size() - 3 + k], pr[1 + k]) << "t = " << hr[0];
    }

  // Hydrostatic-ish at the start: p at 0.05 m depth about rho g d; the tank carries the water (f < 0).
  EXPECT_NEAR(p.rows[0][1], 1000 * 9.81 * 0.05, 0.05 * 1000 * 9.81 * 0.05);
  EXPECT_LT(p.rows[0][2], 0.0);
  // The metric: the largest sample of p.
  double pmax = -1e300;
  for (const auto& r : p.rows) pmax = std::max(pmax, r[1]);
  ASSERT_TRUE(s["metrics"].contains("p_max"));
  EXPECT_NEAR(s["metrics"]["p_max"]["value"].get<double>(), pmax, 1e-9 * pmax);  // probes.csv has 10 digits

  // A restart continues the probes (to the 10 digits written): stop after 20 steps, restart, compare.
  ASSERT_EQ(run(dir + "/case.yaml --out " + dir + "/out_first --max-steps 20"), 0);
  ASSERT_EQ(run(dir + "/case.yaml --out " + dir + "/out_second --restart " + dir + "/out_first/restart.h5"), 0);
  const Csv second = read_csv(dir + "/out_second/probes.csv");
  ASSERT_GT(second.rows.size(), 10u);
  std::size_t matched = 0;
  for (const auto& r2 : second.rows)
    for (const auto& r : p.rows)
      if (r[0] == r2[0]) {
        ++matched;
        for (int k = 1; k < 4; ++k) EXPECT_EQ(r[k], r2[k]) << "t = " << r[0] << ", column " << k;
      }
  EXPECT_EQ(matched, second.rows.size());
}

}  // namespace
