#include "wavestrike/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace wavestrike::common {

void setup_logging(const std::string& program, bool verbose) {
  auto logger = spdlog::stderr_color_mt(program);
  logger->set_pattern("[%n] %^%l%$: %v");
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_default_logger(logger);
}

double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

ProgressLine::ProgressLine(double t_end, double interval_s)
    : t_end_(t_end), interval_s_(interval_s), tty_(isatty(fileno(stderr)) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
  if (tty_) interval_s_ = 0.25;
}

void ProgressLine::update(double t, long long step, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_s_) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = t_end_ > 0 ? t / t_end_ : 0.0;
  const double eta = frac > 1e-9 ? wall * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "%st = %.5g / %.5g s (%5.1f%%)  step %lld  wall %.1f s  ETA %.0f s%s%s%s",
               tty_ ? "\r" : "", t, t_end_, 100.0 * frac, step, wall, eta, extra.empty() ? "" : "  ",
               extra.c_str(), tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void ProgressLine::finish(double t, long long step) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%sdone: t = %.5g s, %lld steps, wall %.2f s\n", (tty_ && printed_) ? "\n" : "", t,
               step, wall);
}

}  // namespace wavestrike::common
