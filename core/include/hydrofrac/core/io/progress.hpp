// Progress of a long run: on a terminal one line rewritten in place (step, simulated time,
// broken springs, steps/s, time left); otherwise a plain log line every log_interval seconds;
// nothing else in quiet mode but diagnoses (a failed run's cause, how to resume after
// Ctrl-C), which are printed in every mode.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace hf::io {

struct ProgressState {
  std::int64_t step = 0;    // steps done
  double time = 0;          // simulated time [s]
  std::int64_t broken = 0;  // broken springs so far
};

enum class ProgressMode { automatic, terminal, log, quiet };  // automatic: terminal if isatty

class ProgressReporter {
 public:
  // total_steps: the step the run ends at (for the ETA); first_step: where it (re)started.
  ProgressReporter(std::int64_t total_steps, std::int64_t first_step = 0,
                   ProgressMode mode = ProgressMode::automatic, std::FILE* out = stderr,
                   double log_interval_s = 10.0, double terminal_interval_s = 0.25);
  // Cheap to call every step: prints only when the interval has passed.
  void update(const ProgressState& s);
  void update(const ProgressState& s, double now_s);  // with an explicit clock (tests)
  // Prints the final state (and ends the terminal line).
  void finish(const ProgressState& s);
  void finish(const ProgressState& s, double now_s);
  // Writes a message on its own line (clearing the terminal progress line first); not in
  // quiet mode.
  void message(const std::string& text);
  // Like message, in every mode: quiet silences progress, not diagnoses.
  void diagnosis(const std::string& text);

  ProgressMode mode() const { return mode_; }
  // "step 1200/5000  t = 3.2e+03 s  broken 57  41.3 steps/s  ETA 1m32s"
  std::string format(const ProgressState& s, double steps_per_s) const;
  static std::string format_duration(double seconds);  // "45s", "3m07s", "2h05m", "3d04h"

 private:
  double now() const;
  void print(const ProgressState& s, double now_s, bool final);
  std::int64_t total_, first_;
  ProgressMode mode_;
  std::FILE* out_;
  double log_interval_, term_interval_;
  double start_s_, last_print_s_ = -1e300;
  std::chrono::steady_clock::time_point t0_;
  std::size_t last_len_ = 0;
  bool line_open_ = false;
};

}  // namespace hf::io
