#include "sim/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace tudp {

std::string human_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%lds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

ProgressOptions progress_options(bool on) {
  ProgressOptions o;
  if (!on) o.mode = ProgressMode::kQuiet;
  return o;
}

Progress::Progress(std::string label, std::string unit, std::int64_t total, std::int64_t start,
                   ProgressOptions options)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      start_(start),
      done_(start),
      o_(std::move(options)),
      mode_(o_.mode) {
  if (mode_ == ProgressMode::kAuto)
    mode_ = isatty(fileno(o_.out)) ? ProgressMode::kBar : ProgressMode::kLines;
  t0_ = now();
}

Progress::~Progress() {
  finish();
}

double Progress::now() const {
  if (o_.clock) return o_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Progress::line(std::int64_t done, double elapsed_s, const std::string& detail) const {
  std::string s = label_;
  if (mode_ == ProgressMode::kBar) {
    const int width = 24;
    const int filled =
        total_ > 0 ? static_cast<int>(width * std::clamp<std::int64_t>(done, 0, total_) / total_) : width;
    s += " [" + std::string(static_cast<size_t>(filled), '#') +
         std::string(static_cast<size_t>(width - filled), '.') + "]";
  }
  char buf[160];
  const double rate = elapsed_s > 0 ? static_cast<double>(done - start_) / elapsed_s : 0.0;
  std::snprintf(buf, sizeof buf, " %lld/%lld %s", static_cast<long long>(done),
                static_cast<long long>(total_), unit_.c_str());
  s += buf;
  if (rate > 0) {
    // per second when there are several a second, else per minute
    if (rate >= 1) {
      std::snprintf(buf, sizeof buf, "  %.1f/s", rate);
    } else {
      std::snprintf(buf, sizeof buf, "  %.1f/min", 60 * rate);
    }
    s += buf;
    s += done >= total_ ? "  in " + human_duration(elapsed_s)
                        : "  ETA " + human_duration(static_cast<double>(total_ - done) / rate);
  }
  if (!detail.empty()) s += "  " + detail;
  return s;
}

void Progress::write(bool final) {
  const double t = now();
  const std::string text = line(done_, t - t0_, detail_);
  if (mode_ == ProgressMode::kBar) {
    std::fprintf(o_.out, "\r%s   ", text.c_str());
    if (final) std::fprintf(o_.out, "\n");
  } else {
    std::fprintf(o_.out, "%s\n", text.c_str());
  }
  std::fflush(o_.out);
  last_draw_ = t;
  drawn_ = true;
}

bool Progress::due() const {
  if (finished_ || mode_ == ProgressMode::kQuiet) return false;
  const double since = now() - last_draw_;
  return mode_ == ProgressMode::kBar ? since >= 0.1 : since >= o_.line_interval_s;
}

void Progress::update(std::int64_t done, const std::string& detail) {
  if (finished_ || mode_ == ProgressMode::kQuiet) return;
  done_ = done;
  detail_ = detail;
  if (due()) write(false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (mode_ == ProgressMode::kQuiet) return;
  write(true);
}

}  // namespace tudp
