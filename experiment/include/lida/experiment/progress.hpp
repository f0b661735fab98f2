#pragma once

// Progress of a run on stderr: nothing, a line every ~10 %, or a bar redrawn in place.

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <ostream>
#include <string>

namespace lida {

enum class ProgressMode {
  kNone,   // nothing
  kLines,  // a start line, a plain line every ~10 %, a final line (not a terminal)
  kBar,    // a bar with trials done/total and the ETA, redrawn in place (a terminal)
};

// "12.3 s" under a minute, else "m:ss" or "h:mm:ss"; "?" for a negative or non-finite time.
std::string clock_text(double seconds);
// Seconds on a steady clock.
double now_s();

// Counts trials done out of a total and shows them as `mode` says; thread-safe.
class Progress {
 public:
  Progress(ProgressMode mode, std::ostream& err, std::size_t total) : mode_(mode), err_(err), total_(total), start_(now_s()) {}

  void begin(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (mode_ == ProgressMode::kNone) return;
    err_ << line << "\n";
    if (mode_ == ProgressMode::kBar) draw();
    err_.flush();
  }

  // `n` more trials done: one from a unit running here, a whole unit's from another rank.
  void add(std::size_t n = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += n;
    if (mode_ == ProgressMode::kBar) {
      const double t = now_s();
      if (t - last_draw_ >= 0.1 || done_ == total_) {
        last_draw_ = t;
        draw();
      }
    } else if (mode_ == ProgressMode::kLines && total_ > 0) {
      const std::size_t decile = done_ * 10 / total_;
      if (decile > decile_) {
        decile_ = decile;
        const double el = now_s() - start_;
        err_ << "progress: " << decile * 10 << "% (" << done_ << "/" << total_ << " trials), " << clock_text(el)
             << " elapsed, ETA " << clock_text(eta(el)) << "\n";
        err_.flush();
      }
    }
  }

  // `n` trials done by an earlier run (--resume): counted, not shown, and left out of the ETA.
  void done_before(std::size_t n) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += n;
    before_ += n;
    if (total_ > 0) decile_ = done_ * 10 / total_;
  }

  void finish(bool interrupted) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (mode_ == ProgressMode::kNone) return;
    if (mode_ == ProgressMode::kBar) {
      draw();
      err_ << "\n";
    }
    err_ << (interrupted ? "interrupted: " : "finished: ") << done_ << "/" << total_ << " trials in "
         << clock_text(now_s() - start_) << "\n";
    err_.flush();
  }

  std::size_t done() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_;
  }
  double elapsed() const { return now_s() - start_; }

 private:
  double eta(double elapsed) const {
    if (done_ <= before_) return -1;
    return elapsed / static_cast<double>(done_ - before_) * static_cast<double>(total_ - std::min(done_, total_));
  }
  void draw() {
    constexpr int kWidth = 30;
    const double frac = total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '-');
    char pct[8];
    std::snprintf(pct, sizeof pct, "%3d%%", static_cast<int>(frac * 100));
    err_ << "\r[" << bar << "] " << pct << "  " << done_ << "/" << total_ << " trials  ETA "
         << clock_text(eta(now_s() - start_)) << "   " << std::flush;
  }

  ProgressMode mode_;
  std::ostream& err_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t before_ = 0;  // of done_, by an earlier run
  std::size_t decile_ = 0;
  double start_;
  double last_draw_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace lida
