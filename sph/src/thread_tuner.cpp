#include "wavestrike/sph/thread_tuner.hpp"

#include <algorithm>

namespace wavestrike::sph {

ThreadTuner::ThreadTuner(int max_threads, int min_threads, int warmup_windows, int block_windows, double block_min_s,
                         long long recheck_windows)
    : max_(std::max(1, max_threads)),
      min_(std::clamp(min_threads, 1, std::max(1, max_threads))),
      warmup_(std::max(0, warmup_windows)),
      block_windows_(std::max(1, block_windows)),
      block_min_s_(block_min_s),
      recheck_(recheck_windows),
      current_(max_) {
  if (min_ < max_) remeasure();
}

void ThreadTuner::remeasure() {
  if (min_ >= max_) return;
  candidate_ = 0;
  current_ = max_;
  skip_ = warmup_;
  block_count_ = -1;  // the block starts at the next window
  block_seconds_per_window_.assign(static_cast<std::size_t>(max_ - min_ + 1), 0.0);
}

void ThreadTuner::start_block(double wall_s) {
  block_start_ = wall_s;
  block_count_ = 0;
}

int ThreadTuner::on_window(double wall_s) {
  if (candidate_ < 0) {
    if (min_ < max_ && recheck_ > 0 && ++since_settled_ >= recheck_) {
      since_settled_ = 0;
      remeasure();
    } else {
      return current_;
    }
  }
  if (skip_ > 0) {  // warm-up at the first candidate: not timed
    --skip_;
    return current_;
  }
  if (block_count_ < 0) {
    start_block(wall_s);
    return current_;
  }
  ++block_count_;  // windows completed since the block started
  const double elapsed = wall_s - block_start_;
  if (block_count_ < block_windows_ || elapsed < block_min_s_) return current_;
  const double per_window = elapsed / block_count_;
  block_seconds_per_window_[static_cast<std::size_t>(candidate_)] = per_window;
  trials_.push_back({current_, block_count_, per_window});
  if (current_ > min_) {  // the next candidate, one thread fewer; its first window is not timed
    ++candidate_;
    current_ = max_ - candidate_;
    block_count_ = -1;
    return current_;
  }
  // Every candidate timed: keep the fastest (ties to more threads).
  const auto best = std::min_element(block_seconds_per_window_.begin(), block_seconds_per_window_.end());
  current_ = max_ - static_cast<int>(best - block_seconds_per_window_.begin());
  candidate_ = -1;
  since_settled_ = 0;
  return current_;
}

}  // namespace wavestrike::sph
