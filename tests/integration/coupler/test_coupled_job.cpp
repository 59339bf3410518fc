// The coupler with the fake FE and the fake SPH in one mpirun: a whole run, the phases, and every way
// a job can fail (each must end with exit != 0, quickly, with a message naming role and window).
#include <gtest/gtest.h>

#include <cmath>

#include "job_runner.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"

using namespace wavestrike;
using namespace wavestrike::test;
using common::SimClock;

namespace {
// 2D, four nodes sinking at 10 m/s into a penalty "water" 5 cm below them: forces grow from zero.
std::string fake_case(const std::string& extra_fe = "", const std::string& extra_sph = "",
                      const std::string& coupling = "{window_timeout_s: 10, output_interval: 0.001}",
                      double t_end = 0.01) {
  return "time: {end: " + std::to_string(t_end) +
         "}\n"
         "structure:\n  backend: fake\n  fake: {dim: 2, nodes: 4, origin: [0.0, 1.0], spacing: [0.1, 0.0], "
         "velocity: [0.0, -10.0], area: 1.0e-4, dt: 1.5e-5, dt_variation: 0.5" +
         extra_fe +
         "}\n"
         "fake_sph: {dt: 1.0e-4, dt_variation: 0.3, stiffness: 1.0e6, surface: 0.95" +
         extra_sph + "}\ncoupling: " + coupling + "\n";
}

void expect_contains(const JobResult& r, const std::string& text) {
  EXPECT_NE(r.output.find(text), std::string::npos) << "missing: " << text << "\n--- output ---\n" << r.output;
}

void expect_fails_fast(const JobResult& r) {
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.wall_s, 10.0) << r.output;
}
}  // namespace

TEST(CoupledJob, WindowsAdvanceToTheEndTimeExactly) {
  const std::string dir = test_dir("full_run");
  const std::string c = write_file(dir + "/case.yaml", fake_case());
  const JobResult r = run_fake_job(dir, c, 2);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const auto summary = read_json(dir + "/coupler/summary.json");
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["t_end_ticks"].get<std::int64_t>(), SimClock::to_ticks_nearest(0.01));
  EXPECT_EQ(summary["sph_ranks"], 2);
  const auto windows = summary["windows"].get<std::int64_t>();
  EXPECT_GT(windows, 100);  // dt_sph <= 1.3e-4 s over 0.01 s
  for (const char* side : {"sph", "fe"})
    for (const char* k : {"compute_s", "wait_s"}) EXPECT_GE(summary["wall"][side][k].get<double>(), 0.0);
  EXPECT_GT(summary["wall"]["coupler"]["work_per_window_us"].get<double>(), 0.0);

  const auto h = common::CsvTable::read(dir + "/coupler/history.csv");
  ASSERT_EQ(static_cast<std::int64_t>(h.rows.size()), windows);
  const auto t = h.column("t"), dt = h.column("dt"), n_sub = h.column("n_sub"), dt_fe = h.column("dt_fe"),
             dt_sph = h.column("dt_sph");
  std::int64_t ticks = 0, n_sub_total = 0, outputs = 0;
  for (std::size_t i = 0; i < h.rows.size(); ++i) {
    const std::int64_t dt_ticks = std::llround(dt[i] * 1e12), dt_fe_ticks = std::llround(dt_fe[i] * 1e12);
    ticks += dt_ticks;
    EXPECT_EQ(std::llround(t[i] * 1e12), ticks) << "window " << i;
    EXPECT_LE(dt[i], dt_sph[i] * (1 + 1e-9)) << "window " << i;
    EXPECT_EQ(static_cast<std::int64_t>(n_sub[i]), (dt_ticks + dt_fe_ticks - 1) / dt_fe_ticks) << "window " << i;
    n_sub_total += static_cast<std::int64_t>(n_sub[i]);
    outputs += (ticks % 1'000'000'000 == 0);
  }
  EXPECT_EQ(ticks, SimClock::to_ticks_nearest(0.01));
  EXPECT_EQ(t.back(), 0.01);
  EXPECT_EQ(outputs, 10);
  EXPECT_EQ(summary["n_sub"]["total_fe_steps"].get<std::int64_t>(), n_sub_total);
  EXPECT_NEAR(summary["n_sub"]["mean"].get<double>(), static_cast<double>(n_sub_total) / windows, 1e-9);
  // The coupler logs the ratio it chose for the first window.
  expect_contains(r, "window 0: sub-cycling n_sub = " + std::to_string(static_cast<int>(n_sub[0])));

  // The FE took exactly the sub-steps the coupler scheduled, and ended on t_end in ticks.
  const auto fe = read_json(dir + "/fe/summary.json");
  EXPECT_EQ(fe["sub_steps"].get<std::int64_t>(), n_sub_total);
  EXPECT_EQ(fe["t_elapsed_ticks"].get<std::int64_t>(), SimClock::to_ticks_nearest(0.01));
  EXPECT_EQ(fe["outputs"], 10);
  EXPECT_EQ(read_json(dir + "/sph/summary.json")["windows"].get<std::int64_t>(), windows);

  // Energy: the fake fluid reports -F.v dt, so the two works cancel; the structure's work is what the
  // FE applied; and it is negative (nodes sink against an upward force).
  const double w_structure = summary["energy"]["work_structure_J"], w_fluid = summary["energy"]["work_fluid_J"];
  EXPECT_LT(w_structure, 0.0);
  EXPECT_NEAR(w_fluid, -w_structure, 1e-9 * std::abs(w_structure));
  EXPECT_NEAR(fe["metrics"]["contact_work"]["value"].get<double>(), w_structure, 1e-9 * std::abs(w_structure));
  EXPECT_NEAR(h.column("work_structure_total").back(), w_structure, 1e-8 * std::abs(w_structure));
}

TEST(CoupledJob, FixedNSubIsUsedInEveryWindow) {
  const std::string dir = test_dir("fixed_n_sub");
  const std::string c = write_file(
      dir + "/case.yaml", fake_case("", "", "{n_sub: 3, window_timeout_s: 10, output_interval: 0.001}", 0.002));
  const JobResult r = run_fake_job(dir, c);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = common::CsvTable::read(dir + "/coupler/history.csv");
  for (double n : h.column("n_sub")) EXPECT_EQ(n, 3.0);
  // 3 sub-steps of at most dt_fe (7.5e-6 .. 2.25e-5 s) bound the window below dt_sph.
  const auto dt = h.column("dt"), dt_fe = h.column("dt_fe");
  for (std::size_t i = 0; i < dt.size(); ++i) EXPECT_LE(dt[i], 3 * dt_fe[i] * (1 + 1e-9));
  expect_contains(r, "fixed by the case");
}

TEST(CoupledJob, RelaxationThenTransient) {
  const std::string dir = test_dir("relaxation");
  const std::string c = write_file(
      dir + "/case.yaml",
      fake_case("", "",
                "{window_timeout_s: 10, output_interval: 0.001, relaxation: {duration: 0.002, constraints: "
                "no_rotation}}",
                0.003));
  const JobResult r = run_fake_job(dir, c);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/coupler/summary.json");
  const auto fe = read_json(dir + "/fe/summary.json"), sph = read_json(dir + "/sph/summary.json");
  EXPECT_GT(s["windows_relaxation"].get<int>(), 0);
  EXPECT_EQ(sph["relaxation_windows"], s["windows_relaxation"]);
  // The relaxed state, then the transient's output windows at or after each multiple of the default
  // restart interval time.end / 4 = 0.75 ms: at 1 and 2 ms (the last window writes the final state anyway).
  EXPECT_EQ(fe["restarts"], 3);
  EXPECT_EQ(sph["restarts"], 3);
  EXPECT_EQ(fe["t_elapsed_ticks"].get<std::int64_t>(), SimClock::to_ticks_nearest(0.005));
  const auto h = common::CsvTable::read(dir + "/coupler/history.csv");
  const auto phase = h.column("phase"), t = h.column("t");
  std::size_t first_transient = 0;
  while (first_transient < phase.size() && phase[first_transient] == 0) ++first_transient;
  ASSERT_GT(first_transient, 0u);
  EXPECT_EQ(t[first_transient - 1], 0.002);  // relaxation ends exactly on its duration
  EXPECT_LT(t[first_transient], 0.002);      // the transient phase clock starts again at 0
  EXPECT_EQ(t.back(), 0.003);
  expect_contains(r, "end of relaxation");
}

TEST(CoupledJob, CaseHashMismatchStopsTheJobNamingBothHashes) {
  const std::string dir = test_dir("hash_mismatch");
  const std::string c = write_file(dir + "/case.yaml", fake_case());
  const std::string other = write_file(dir + "/other.yaml", fake_case() + "# edited\n");
  const JobResult r = run_fake_job(dir, c, 1, other);
  expect_fails_fast(r);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_contains(r, "case-file mismatch: the coupler read '" + c + "' (hash 0x");
  expect_contains(r, "but sph read '" + other + "' (hash 0x");
  EXPECT_FALSE(std::filesystem::exists(dir + "/coupler/summary.json"));
}

TEST(CoupledJob, StaleWindowIndexIsAnError) {
  const std::string dir = test_dir("stale_window");
  const std::string c = write_file(dir + "/case.yaml", fake_case(", fault: {window: 3, mode: stale_window}"));
  const JobResult r = run_fake_job(dir, c);
  expect_fails_fast(r);
  expect_contains(r, "window 3: fe sent a StructureState for window 2; the participants are out of step");
}

TEST(CoupledJob, ParticipantAbortStopsTheJob) {
  const std::string dir = test_dir("abort");
  const std::string c = write_file(dir + "/case.yaml", fake_case("", ", fault: {window: 4, rank: 1, mode: abort}"));
  const JobResult r = run_fake_job(dir, c, 2);
  expect_fails_fast(r);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  expect_contains(r, "sph rank 1, window 4: fault injected by the test case (fake sph, mode abort)");
}

TEST(CoupledJob, UncaughtExceptionStopsTheJob) {
  const std::string dir = test_dir("throw");
  const std::string c = write_file(dir + "/case.yaml", fake_case(", fault: {window: 2, mode: throw}"));
  const JobResult r = run_fake_job(dir, c);
  expect_fails_fast(r);
  expect_contains(r, "fe rank 0, window 2: uncaught exception: fault injected by the test case");
}

TEST(CoupledJob, NaNForceStopsTheJobNamingTheNode) {
  const std::string dir = test_dir("nan");
  const std::string c = write_file(dir + "/case.yaml", fake_case("", ", fault: {window: 6, rank: 1, mode: nan}"));
  const JobResult r = run_fake_job(dir, c, 2);
  expect_fails_fast(r);
  expect_contains(r, "sph rank 1, window 6: the contact force of interface node 100 (index 0, component 0) is nan");
}

// The structure back-end runner checks each window that the back end's clock ends on the window's end.
TEST(CoupledJob, BackEndClockOffTheWindowEndStopsTheJob) {
  const std::string dir = test_dir("clock_skew");
  const std::string c = write_file(dir + "/case.yaml", fake_case(", fault: {window: 3, mode: clock_skew}"));
  const JobResult r = run_fake_job(dir, c);
  expect_fails_fast(r);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  expect_contains(r, "window 3: the back end's clock reads t = ");
  expect_contains(r, "(1 ticks off)");
}

TEST(CoupledJob, ParticipantThatExitsEndsTheJob) {
  const std::string dir = test_dir("exit");
  const std::string c = write_file(dir + "/case.yaml", fake_case(", fault: {window: 5, mode: exit}"));
  const JobResult r = run_fake_job(dir, c);
  expect_fails_fast(r);
}

TEST(CoupledJob, HangingParticipantHitsTheWindowTimeout) {
  const std::string dir = test_dir("hang");
  const std::string c = write_file(dir + "/case.yaml",
                                   fake_case(", fault: {window: 5, mode: hang}", "",
                                             "{window_timeout_s: 1.5, output_interval: 0.001}"));
  const JobResult r = run_fake_job(dir, c);
  expect_fails_fast(r);
  expect_contains(r, "coupler rank 0, window 5: no StructureState for window 5 from fe within 1.5 s");
}

TEST(CoupledJob, WaitingDoesNotBurnACore) {
  // SPH computes (busy) 5 ms per window for 200 windows = 1 s; the coupler and the FE wait meanwhile.
  const std::string dir = test_dir("no_spin");
  const std::string c = write_file(dir + "/case.yaml", fake_case("", ", busy_s: 0.005", "{window_timeout_s: 10}", 0.02));
  const JobResult r = run_fake_job(dir, c);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/coupler/summary.json");
  const double wall = s["wall_time_s"], cpu = s["cpu_s"];
  EXPECT_GT(wall, 0.9);
  // A spinning coupler would use ~ all of its wall time (or half, sharing a core with SPH).
  EXPECT_LT(cpu, 0.25 * wall) << "coupler CPU " << cpu << " s over " << wall << " s wall";
  // The FE waited most of the time: its wait time is measured, and is most of its wall time.
  EXPECT_GT(s["wall"]["fe"]["wait_s"].get<double>(), 0.8);
}

TEST(CoupledJob, FeWithTwoRanksGetsTheForcesOnEveryRank) {
  const std::string dir = test_dir("fe_two_ranks");
  const std::string c = write_file(dir + "/case.yaml", fake_case("", "", "{window_timeout_s: 10}", 0.002));
  const JobResult r = run_fake_job(dir, c, 1, "", 2);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_contains(r, "fe (2 ranks)");
  const auto fe = read_json(dir + "/fe/summary.json");
  EXPECT_EQ(fe["ranks"], 2);
  EXPECT_EQ(fe["sub_steps"], read_json(dir + "/coupler/summary.json")["n_sub"]["total_fe_steps"]);
}

TEST(CoupledJob, WaitingForTheOthersToFinishDoesNotBurnACore) {
  // SPH spends 1.5 s after the run (its final output) before finalize(); the FE, done, waits meanwhile.
  const std::string dir = test_dir("finalize_no_spin");
  const std::string c = write_file(dir + "/case.yaml", fake_case("", ", linger_s: 1.5", "{window_timeout_s: 10}", 0.002));
  const JobResult r = run_fake_job(dir, c);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto f = read_json(dir + "/fe/finalize.json");
  EXPECT_GT(f["wall_s"].get<double>(), 1.0);
  EXPECT_LT(f["cpu_s"].get<double>(), 0.25 * f["wall_s"].get<double>()) << f.dump();
}
