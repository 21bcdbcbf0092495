// One progress reporter for long work (demos, training, evaluation, sweeps). On a terminal it redraws
// a live bar in place; on anything else (a log file, CI, a Slurm job's output) it writes a plain line
// every few seconds instead, so that a log holds lines, not one line of carriage returns; quiet, it
// writes nothing. Every line gives done/total, the rate, the ETA and the caller's detail.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace tudp {

enum class ProgressMode {
  kAuto,   // kBar when the stream is a terminal, else kLines
  kBar,    // one line redrawn with '\r' at most every 0.1 s, a newline at the end
  kLines,  // a full line every `line_interval_s` seconds, and the last one at the end
  kQuiet,  // nothing
};

struct ProgressOptions {
  ProgressMode mode = ProgressMode::kAuto;
  std::FILE* out = stderr;
  double line_interval_s = 5.0;
  // seconds since some fixed point; steady_clock's when empty (tests pass their own)
  std::function<double()> clock;
};

class Progress {
 public:
  // `label` begins each line ("demos", "train", "eval"), `unit` names what is counted ("episodes");
  // `total` items, `start` of which were done before this run and do not count in the rate
  Progress(std::string label, std::string unit, std::int64_t total, std::int64_t start = 0,
           ProgressOptions options = {});
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();  // finish()es

  // `done` items so far (of total), with `detail` after the figures (a loss, a phase)
  void update(std::int64_t done, const std::string& detail = {});
  // the last line (and the newline after a bar); once, later calls do nothing
  void finish();

  // whether an update now would be written (not quiet, not finished, its interval over): what a
  // caller whose count costs I/O asks before counting
  bool due() const;
  ProgressMode mode() const { return mode_; }
  // the text of a line for `done` items after `elapsed_s` seconds (no '\r', no newline)
  std::string line(std::int64_t done, double elapsed_s, const std::string& detail) const;

 private:
  double now() const;
  void write(bool final);

  std::string label_, unit_;
  std::int64_t total_, start_, done_;
  std::string detail_;
  ProgressOptions o_;
  ProgressMode mode_;
  double t0_ = 0, last_draw_ = -1e300;
  bool drawn_ = false, finished_ = false;
};

// the defaults, quiet unless `on` (the options' `progress` flag, off under --quiet or --json)
ProgressOptions progress_options(bool on);

// "42s", "3m05s", "2h07m": a duration for people
std::string human_duration(double seconds);

}  // namespace tudp
