#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/coupler/backends.hpp"
#include "wavestrike/coupler/launch_plan.hpp"
#include "wavestrike/coupler/run_summary.hpp"

using namespace wavestrike::coupler;
using wavestrike::common::CaseNode;

namespace {
CouplingCase parse(const std::string& yaml) {
  return CouplingCase::from_node(CaseNode::load_string(yaml, "cases/slam/case.yaml"));
}

LaunchOptions options(int sph_ranks, int cores) {
  LaunchOptions o;
  o.case_file = "cases/slam/case.yaml";
  o.out_dir = "out";
  o.bin_dir = "/opt/ws/bin";
  o.sph_ranks = sph_ranks;
  o.cores = cores;
  o.timeout_s = 600;
  return o;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }
}  // namespace

TEST(LaunchPlan, CoupledCaseIsOneMpmdLine) {
  LaunchOptions o = options(1, 8);
  o.as_root = true;
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o);
  EXPECT_TRUE(p.coupled);
  EXPECT_EQ(p.command_line(),
            "mpirun --allow-run-as-root --timeout 600 --mca mpi_yield_when_idle 1 "
            "-np 1 env MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 /opt/ws/bin/wavestrike-coupler cases/slam/case.yaml --out out/coupler : "
            "-np 1 env OMP_NUM_THREADS=8 MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 /opt/ws/bin/wavestrike-sph cases/slam/case.yaml --out out/sph --threads-min 7 : "
            "-np 1 env OMP_NUM_THREADS=1 MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 /opt/ws/bin/wavestrike-fe cases/slam/case.yaml --out out/fe");
  // The SPH takes every core, and may drop to one fewer where the FE's sub-steps compete for it.
  EXPECT_EQ(p.sph_threads, 8);
  EXPECT_EQ(p.sph_threads_min, 7);
  EXPECT_FALSE(p.oversubscribe);
  EXPECT_TRUE(p.warnings.empty());
}

TEST(LaunchPlan, SeveralSphRanksKeepTheRankLayout) {
  LaunchOptions o = options(2, 8);
  o.sph_program = "wavestrike-fake-sph";  // the client's multi-rank path is tested with the fake SPH
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o);
  EXPECT_EQ(p.sph_threads, 4);
  EXPECT_FALSE(has(p.argv, "--threads-min"));  // only wavestrike-sph takes it
  EXPECT_EQ(p.role_of_rank(0), "coupler");
  EXPECT_EQ(p.role_of_rank(1), "sph");
  EXPECT_EQ(p.role_of_rank(2), "sph");
  EXPECT_EQ(p.role_of_rank(3), "fe");
}

TEST(LaunchPlan, TwoCoresOversubscribeAndTheSphMayUseBoth) {
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fake}\n"), options(1, 2));
  EXPECT_TRUE(p.oversubscribe);  // coupler + SPH + FE: 3 ranks on 2 slots
  EXPECT_TRUE(has(p.argv, "--oversubscribe"));
  EXPECT_FALSE(has(p.argv, "--allow-run-as-root"));
  EXPECT_EQ(p.sph_threads, 2);
  EXPECT_EQ(p.sph_threads_min, 1);
  EXPECT_TRUE(has(p.argv, "--threads-min"));
  EXPECT_TRUE(has(p.argv, "/opt/ws/bin/wavestrike-fake-fe"));  // backend fake -> its program
}

TEST(LaunchPlan, OversubscribeIsDecidedFromTheMachineSlotsNotFromCores) {
  // `wavestrike run --cores 3` on a 2-core machine: mpirun has 2 slots for 3 ranks.
  LaunchOptions o = options(1, 3);
  o.slots = 2;
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o);
  EXPECT_TRUE(p.oversubscribe);
  EXPECT_TRUE(has(p.argv, "--oversubscribe"));
  EXPECT_EQ(p.sph_threads, 3);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("--cores 3 is more than the 2 cores"), std::string::npos) << p.warnings[0];
  // Enough slots: no --oversubscribe, whatever --cores says.
  o.cores = 2;
  o.slots = 16;
  EXPECT_FALSE(plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o).oversubscribe);
}

TEST(LaunchPlan, WaitsSpinOnlyWhereEveryProcessHasACore) {
  const CouplingCase c = parse("time: {end: 1}\nstructure: {backend: fe}\n");
  LaunchOptions o = options(1, 14);
  o.slots = 16;  // 14 SPH threads + coupler + FE fit
  LaunchPlan p = plan_launch(c, o);
  EXPECT_TRUE(p.spin_waits);
  EXPECT_EQ(std::count(p.argv.begin(), p.argv.end(), "WAVESTRIKE_COUPLING_SPIN_US=100000"), 3);
  o.cores = 16;  // the SPH takes every core: the coupler and the FE share them and must not spin
  p = plan_launch(c, o);
  EXPECT_FALSE(p.spin_waits);
  EXPECT_EQ(std::count(p.argv.begin(), p.argv.end(), "WAVESTRIKE_COUPLING_SPIN_US=100000"), 0);
  EXPECT_FALSE(plan_launch(c, options(1, 2)).spin_waits);
}

TEST(LaunchPlan, RealSphRunsSeveralRanksForFluidOnlyAndCoupledCases) {
  // A coupled case: the SPH context of the job has -np 2 (issue 15: the coupled interface is decomposed).
  const LaunchPlan coupled = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), options(2, 4));
  bool found = false;
  for (auto it = coupled.argv.begin(); it + 1 != coupled.argv.end(); ++it)
    if (*it == "-np" && *(it + 1) == "2") found = true;
  EXPECT_TRUE(found) << coupled.command_line();
  // A fluid-only case runs decomposed: one mpirun with -np 2 of wavestrike-sph.
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nsph: {dp: 0.01}\n"), options(2, 4));
  const auto np = std::find(p.argv.begin(), p.argv.end(), "-np");
  ASSERT_NE(np, p.argv.end());
  EXPECT_EQ(*(np + 1), "2");
}

TEST(LaunchPlan, MachineSlotsAreThePhysicalCoresThisProcessMayUse) {
  const int slots = machine_slots();
  EXPECT_GE(slots, 1);
  EXPECT_LE(slots, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

TEST(LaunchPlan, EveryBackendMapsToItsProgram) {
  for (const Backend& b : kBackends) {
    const LaunchPlan p =
        plan_launch(parse(std::string("time: {end: 1}\nstructure: {backend: ") + b.name + "}\n"), options(1, 4));
    EXPECT_EQ(p.programs.at(2), std::string("/opt/ws/bin/") + b.program);
  }
}

TEST(LaunchPlan, FluidOnlyCaseRunsSphAlone) {
  const CouplingCase c = parse("time: {end: 1}\nsph: {dp: 0.01}\n");
  LaunchPlan p = plan_launch(c, options(1, 4));
  EXPECT_FALSE(p.coupled);
  EXPECT_EQ(p.command_line(), "env OMP_NUM_THREADS=4 MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 /opt/ws/bin/wavestrike-sph cases/slam/case.yaml --out out");
  EXPECT_EQ(p.sph_threads_min, 4);  // no FE to leave a core to
  LaunchOptions two = options(2, 4);
  two.sph_program = "wavestrike-fake-sph";
  p = plan_launch(c, two);
  EXPECT_EQ(p.command_line(),
            "mpirun --timeout 600 --mca mpi_yield_when_idle 1 -np 2 env OMP_NUM_THREADS=2 MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456 "
            "/opt/ws/bin/wavestrike-fake-sph cases/slam/case.yaml --out out");
  EXPECT_EQ(p.role_of_rank(1), "sph");
}

TEST(LaunchPlan, SphProgramMayBeAPathAndArgumentsAreQuoted) {
  LaunchOptions o = options(1, 4);
  o.sph_program = "/tmp/my sph";
  o.timeout_s = 0;
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o);
  EXPECT_TRUE(has(p.argv, "/tmp/my sph"));
  EXPECT_FALSE(has(p.argv, "--timeout"));
  EXPECT_NE(p.command_line().find("'/tmp/my sph'"), std::string::npos);
}

TEST(LaunchPlan, MpirunRankMessagesGetTheirRole) {
  LaunchOptions o = options(2, 4);
  o.sph_program = "wavestrike-fake-sph";
  const LaunchPlan p = plan_launch(parse("time: {end: 1}\nstructure: {backend: fe}\n"), o);
  EXPECT_EQ(annotate_ranks("mpirun noticed that process rank 3 with PID 0 on node vm exited on signal 9 (Killed).", p),
            "mpirun noticed that process rank 3 with PID 0 on node vm exited on signal 9 (Killed). [rank 3 = fe]");
  EXPECT_EQ(annotate_ranks("MPI_ABORT was invoked on rank 1 in communicator MPI_COMM_WORLD", p),
            "MPI_ABORT was invoked on rank 1 in communicator MPI_COMM_WORLD [rank 1 = sph]");
  EXPECT_EQ(annotate_ranks("  Process name: [[4711,1],0]", p), "  Process name: [[4711,1],0] [rank 0 = coupler]");
  EXPECT_EQ(annotate_ranks("[coupler] info: window 3", p), "[coupler] info: window 3");
}

TEST(RunSummary, CombinesTheParticipantsSummaries) {
  const auto dir = std::filesystem::temp_directory_path() / "wavestrike_run_summary_test";
  std::filesystem::remove_all(dir);
  for (const char* d : {"coupler", "sph", "fe"}) std::filesystem::create_directories(dir / d);
  std::ofstream(dir / "coupler/summary.json")
      << R"({"status":"ok","windows":120,"t_end":0.5,"n_sub":{"mean":6.5,"max":9},
            "wall":{"sph":{"compute_s":3.0,"wait_s":1.0},"fe":{"compute_s":2.0,"wait_s":2.5},
                    "coupler":{"wait_for_sph_s":2.0,"wait_for_fe_s":1.5,"work_per_window_us":40}},
            "energy":{"work_structure_J":-1.5}})";
  std::ofstream(dir / "sph/summary.json") << R"({"status":"ok","metrics":{"peak_pressure":{"value":1e5}}})";
  // fe wrote nothing (it crashed)
  LaunchOptions o = options(1, 2);
  o.out_dir = dir.string();
  const CouplingCase c = parse("time: {end: 0.5}\nstructure: {backend: fe}\n");
  const LaunchPlan p = plan_launch(c, o);
  const auto j = combine_summaries(c, p, 0, 12.5);
  EXPECT_EQ(j["case"], "slam");
  EXPECT_EQ(j["status"], "failed");  // fe has no summary
  EXPECT_EQ(j["windows"], 120);
  EXPECT_EQ(j["mean_n_sub"], 6.5);
  EXPECT_EQ(j["wall"]["sph_compute_s"], 3.0);
  EXPECT_EQ(j["wall"]["fe_wait_s"], 2.5);
  EXPECT_EQ(j["wall"]["coupler_wait_s"], 3.5);
  EXPECT_EQ(j["metrics"]["sph"]["peak_pressure"]["value"], 1e5);
  EXPECT_TRUE(j["metrics"]["fe"].is_null());
  EXPECT_EQ(j["wall_time_s"], 12.5);
  std::ofstream(dir / "fe/summary.json") << R"({"status":"ok","metrics":{}})";
  EXPECT_EQ(combine_summaries(c, p, 0, 1.0)["status"], "ok");
  EXPECT_EQ(combine_summaries(c, p, 3, 1.0)["status"], "failed");
  std::filesystem::remove_all(dir);
}
