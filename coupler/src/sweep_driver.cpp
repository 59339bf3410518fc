// run_sweep: writes the case copies, starts `wavestrike run` for each grid point that has no finished
// result (its output in DIR/<run>/run.log), enforces the per-run timeout, keeps one progress line and
// writes sweep.csv after every run, then renders sweep.png.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupler/sweep.hpp"

namespace wavestrike::coupler::sweep {

namespace fs = std::filesystem;

namespace {
volatile sig_atomic_t g_interrupted = 0;
volatile pid_t g_run_group = -1;

void on_signal(int) {
  g_interrupted = 1;
  if (g_run_group > 0) kill(-g_run_group, SIGTERM);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string clock_text(double s) {
  if (!(s >= 0)) return "-";
  const long t = static_cast<long>(s + 0.5);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

/// Starts argv in its own process group with stdout and stderr appended to `log`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "wavestrike sweep: cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so that the group exists before we might signal it
  return pid;
}

class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(isatty(fileno(stderr)) != 0) {}
  void show(std::size_t k, const std::string& run, double elapsed, double eta, const std::string& last) {
    const std::string line = fmt::format("sweep {}/{}  {}  elapsed {}  ETA {}{}", k, total_, run, clock_text(elapsed),
                                         clock_text(eta), last.empty() ? "" : "  (last: " + last + ")");
    if (tty_) {
      std::fprintf(stderr, "\r%-*s", static_cast<int>(std::max(width_, line.size())), line.c_str());
      width_ = line.size();
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  bool tty() const { return tty_; }
  void done() {
    if (tty_ && width_) std::fprintf(stderr, "\n");
  }

 private:
  std::size_t total_, width_ = 0;
  bool tty_;
};

RunRecord record_of(const fs::path& dir, int code, double measured_wall, bool timed_out, double timeout_s) {
  RunRecord r;
  r.exit_code = code;
  r.timeout_s = timeout_s;
  nlohmann::json summary;
  {
    std::ifstream in(dir / "summary.json");
    if (in) try {
        summary = nlohmann::json::parse(in);
      } catch (const std::exception&) {
        summary = nullptr;
      }
  }
  r.metrics = read_metrics(summary);
  const double wall = summary.is_object() && summary.contains("wall_time_s") && summary["wall_time_s"].is_number()
                          ? summary["wall_time_s"].get<double>()
                      : summary.is_object() && summary.contains("wall_s") && summary["wall_s"].is_number()
                          ? summary["wall_s"].get<double>()
                          : measured_wall;
  r.wall_s = timed_out ? measured_wall : wall;
  const bool summary_ok = summary.is_object() && summary.value("status", "") == "ok";
  if (timed_out) {
    r.status = "timeout";
    r.reason = fmt::format("no result within --timeout {:g} s", timeout_s);
  } else if (code == 0 && summary_ok) {
    r.status = "ok";
  } else {
    r.status = code == common::kExitBadInput ? "refused" : "failed";
    r.reason = failure_reason(dir.string(), code, read_text(dir / "run.log"));
    if (code == 0) r.reason = "exit code 0 but no summary.json with status ok";
  }
  return r;
}
}  // namespace

int run_sweep(const Options& o) {
  // ---- everything is checked before anything runs ----
  std::vector<Parameter> params;
  YAML::Node original;
  std::vector<std::vector<std::size_t>> points;
  std::vector<std::string> names, texts;
  try {
    if (o.vary.empty()) throw std::invalid_argument("give at least one --vary KEY=v1,v2,...");
    for (const auto& v : o.vary) params.push_back(parse_vary(v));
    for (std::size_t i = 0; i < params.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        for (const auto& k : params[i].keys)
          if (std::find(params[j].keys.begin(), params[j].keys.end(), k) != params[j].keys.end())
            throw std::invalid_argument("key '" + k + "' is in two --vary options");
    original = common::CaseNode::load_file(o.case_file).yaml();
    points = grid(params);
    for (const auto& p : points) {
      std::string name = run_name(params, p);
      if (std::find(names.begin(), names.end(), name) != names.end()) name += fmt::format("_{}", names.size());
      names.push_back(name);
      texts.push_back(case_copy(original, o.case_file, params, p));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavestrike sweep: %s\n", e.what());
    return common::kExitBadInput;
  }

  const fs::path out(o.out_dir);
  if (o.dry_run) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const fs::path dir = out / names[i];
      const bool kept = is_finished(dir.string(), o.timeout_s) && fs::exists(dir / "case.yaml") &&
                        read_text(dir / "case.yaml") == texts[i];
      std::printf("%s  %s  %s run %s --out %s\n", names[i].c_str(), kept ? "kept" : "to run", o.launcher.c_str(),
                  (dir / "case.yaml").c_str(), dir.c_str());
    }
    return 0;
  }
  try {
    common::make_output_dir(o.out_dir);
    nlohmann::json meta{{"case", fs::absolute(o.case_file).string()}, {"metrics", o.metrics}, {"timeout_s", o.timeout_s}};
    meta["parameters"] = nlohmann::json::array();
    for (const auto& p : params) meta["parameters"].push_back({{"keys", p.keys}, {"levels", p.levels}});
    meta["runs"] = names;
    common::write_text_atomic((out / "sweep.json").string(), meta.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavestrike sweep: %s\n", e.what());
    return common::kExitRunFailed;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::fprintf(stderr, "wavestrike sweep: %zu runs of %s into %s\n", points.size(), o.case_file.c_str(),
               o.out_dir.c_str());
  std::vector<RunRecord> records(points.size());
  Progress progress(points.size());
  const double start = common::wall_seconds();
  double run_time_done = 0;
  int runs_done = 0, kept = 0;
  std::string last;
  auto write_csv = [&](std::size_t upto) {
    std::vector<std::vector<std::size_t>> pts(points.begin(), points.begin() + upto);
    std::vector<std::string> nm(names.begin(), names.begin() + upto);
    std::vector<RunRecord> rc(records.begin(), records.begin() + upto);
    common::write_text_atomic((out / "sweep.csv").string(), csv_table(params, pts, nm, rc));
  };

  for (std::size_t i = 0; i < points.size(); ++i) {
    const fs::path dir = out / names[i];
    const fs::path case_path = dir / "case.yaml";
    const double now = common::wall_seconds() - start;
    const std::size_t left = points.size() - i;
    const double eta = runs_done ? run_time_done / runs_done * static_cast<double>(left) : -1;
    if (is_finished(dir.string(), o.timeout_s) && fs::exists(case_path) && read_text(case_path) == texts[i]) {
      // Finished earlier with the same case text: keep it (a record written by an earlier sweep, or
      // summary.json of a run that ended after the sweep was interrupted).
      std::ifstream in(dir / "sweep_run.json");
      if (in) {
        records[i] = RunRecord::from_json(nlohmann::json::parse(in));
      } else {
        // The run ended after the sweep was stopped: its summary has the status (and a coupled one the code).
        std::ifstream sin(dir / "summary.json");
        const auto summary = nlohmann::json::parse(sin, nullptr, false);
        const bool ok = summary.is_object() && summary.value("status", "") == "ok";
        const int code = ok ? 0 : summary.is_object() ? summary.value("exit_code", common::kExitRunFailed) : 3;
        records[i] = record_of(dir, code, 0, false, o.timeout_s);
        common::write_text_atomic((dir / "sweep_run.json").string(), records[i].to_json().dump(2) + "\n");
      }
      ++kept;
      progress.show(i + 1, names[i] + " (kept)", now, eta, last);
      continue;
    }
    progress.show(i + 1, names[i], now, eta, last);
    // A fresh folder: nothing of an interrupted attempt (or of a case text that changed) is left over.
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir);
    common::write_text_atomic(case_path.string(), texts[i]);

    std::vector<std::string> argv{o.launcher, "run", case_path.string(), "--out", dir.string(), "--cores",
                                  std::to_string(o.cores), "--sph-ranks", std::to_string(o.sph_ranks)};
    // mpirun's own limit backs up ours (a coupled job's ranks then stop even if a signal is lost).
    if (o.timeout_s > 0) argv.insert(argv.end(), {"--timeout", fmt::format("{:g}", std::ceil(o.timeout_s + 30))});
    if (!o.sph_program.empty()) argv.insert(argv.end(), {"--sph-program", o.sph_program});
    const double t0 = common::wall_seconds();
    pid_t pid;
    try {
      pid = spawn(argv, (dir / "run.log").string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "\nwavestrike sweep: %s\n", e.what());
      return common::kExitRunFailed;
    }
    g_run_group = pid;
    int status = 0;
    bool timed_out = false, term_sent = false;
    double kill_at = 0, refreshed = 0;
    for (;;) {
      const pid_t w = waitpid(pid, &status, WNOHANG);
      if (w == pid) break;
      const double ran = common::wall_seconds() - t0;
      if (!term_sent && o.timeout_s > 0 && ran > o.timeout_s) {
        timed_out = term_sent = true;
        kill(-pid, SIGTERM);
        kill_at = ran + 10;
      }
      if (g_interrupted && !term_sent) {
        term_sent = true;
        kill_at = ran + 10;
      }
      if (term_sent && ran > kill_at) kill(-pid, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (progress.tty() && ran - refreshed > 1.0) {  // the elapsed time ticks on a terminal
        refreshed = ran;
        const double done_eta = runs_done ? run_time_done / runs_done * static_cast<double>(left) : -1;
        progress.show(i + 1, names[i], common::wall_seconds() - start, done_eta > 0 ? std::max(0.0, done_eta - ran) : -1,
                      last);
      }
    }
    g_run_group = -1;
    const double wall = common::wall_seconds() - t0;
    if (g_interrupted) {
      progress.done();
      std::fprintf(stderr, "wavestrike sweep: interrupted during %s; run the same command again to resume\n",
                   names[i].c_str());
      write_csv(i);
      return 130;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    records[i] = record_of(dir, code, wall, timed_out, o.timeout_s);
    common::write_text_atomic((dir / "sweep_run.json").string(), records[i].to_json().dump(2) + "\n");
    // The ETA averages the runs that ran: a setting refused before its job starts (exit 2, a fraction of
    // a second) would make the remaining runs look far shorter than they are.
    if (code != common::kExitBadInput) {
      run_time_done += wall;
      ++runs_done;
    }
    last = names[i] + " " + records[i].status;
    write_csv(i + 1);
  }
  const double total = common::wall_seconds() - start;
  progress.show(points.size(), "done", total, 0, last);
  progress.done();
  write_csv(points.size());

  int ok = 0;
  for (const auto& r : records) ok += r.status == "ok";
  std::fprintf(stderr, "wavestrike sweep: %zu runs (%d run now, %d kept from before), %d ok, %zu not; %s in %s\n",
               points.size(), runs_done, kept, ok, points.size() - ok, (out / "sweep.csv").c_str(),
               clock_text(total).c_str());
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].status != "ok")
      std::fprintf(stderr, "  %s: %s: %s\n", names[i].c_str(), records[i].status.c_str(), records[i].reason.c_str());
  for (const auto& m : o.metrics) {
    bool seen = false;
    for (const auto& r : records)
      for (const auto& x : r.metrics) seen = seen || x.name == m;
    if (!seen) std::fprintf(stderr, "wavestrike sweep: warning: no run has a metric '%s' (--metric)\n", m.c_str());
  }

  if (o.plot) {
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    if (o.plot_script.empty() || !fs::exists(o.plot_script)) {
      std::fprintf(stderr, "wavestrike sweep: no plot script (%s); sweep.png not drawn\n", o.plot_script.c_str());
    } else {
      std::string cmd = "'" + python + "' '" + o.plot_script + "' '" + (out / "sweep.csv").string() + "' --out '" +
                        (out / "sweep.png").string() + "'";
      for (const auto& m : o.metrics) cmd += " --metric '" + m + "'";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "wavestrike sweep: the plot failed (%s)\n", cmd.c_str());
      else
        std::fprintf(stderr, "wavestrike sweep: %s\n", (out / "sweep.png").c_str());
    }
  }
  return 0;
}

}  // namespace wavestrike::coupler::sweep
