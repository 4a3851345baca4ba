#include <unistd.h>

#include <cmath>

#include "hydrofrac/core/io/progress.hpp"

namespace hf::io {

ProgressReporter::ProgressReporter(std::int64_t total_steps, std::int64_t first_step,
                                   ProgressMode mode, std::FILE* out, double log_interval_s,
                                   double terminal_interval_s)
    : total_(total_steps),
      first_(first_step),
      mode_(mode),
      out_(out),
      log_interval_(log_interval_s),
      term_interval_(terminal_interval_s),
      t0_(std::chrono::steady_clock::now()) {
  if (mode_ == ProgressMode::automatic)
    mode_ = (out_ && ::isatty(::fileno(out_))) ? ProgressMode::terminal : ProgressMode::log;
  start_s_ = 0;
}

double ProgressReporter::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string ProgressReporter::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const auto t = static_cast<long long>(std::llround(s));
  if (t < 60)
    std::snprintf(b, sizeof b, "%llds", t);
  else if (t < 3600)
    std::snprintf(b, sizeof b, "%lldm%02llds", t / 60, t % 60);
  else if (t < 86400)
    std::snprintf(b, sizeof b, "%lldh%02lldm", t / 3600, (t % 3600) / 60);
  else
    std::snprintf(b, sizeof b, "%lldd%02lldh", t / 86400, (t % 86400) / 3600);
  return b;
}

std::string ProgressReporter::format(const ProgressState& s, double rate) const {
  char b[256];
  const double left = rate > 0 ? static_cast<double>(total_ - s.step) / rate : NAN;
  std::snprintf(b, sizeof b, "step %lld/%lld  t = %.4g s  broken %lld  %.3g steps/s  ETA %s",
                static_cast<long long>(s.step), static_cast<long long>(total_), s.time,
                static_cast<long long>(s.broken), rate, format_duration(left).c_str());
  return b;
}

void ProgressReporter::print(const ProgressState& s, double now_s, bool final) {
  const double el = now_s - start_s_;
  const double rate = el > 0 ? static_cast<double>(s.step - first_) / el : 0.0;
  std::string line = format(s, rate);
  if (final) line += "  (done in " + format_duration(el) + ")";
  if (mode_ == ProgressMode::terminal) {
    std::string pad = line.size() < last_len_ ? std::string(last_len_ - line.size(), ' ') : "";
    std::fprintf(out_, "\r%s%s%s", line.c_str(), pad.c_str(), final ? "\n" : "");
    last_len_ = line.size();
    line_open_ = !final;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  last_print_s_ = now_s;
}

void ProgressReporter::update(const ProgressState& s) { update(s, now()); }
void ProgressReporter::update(const ProgressState& s, double now_s) {
  if (mode_ == ProgressMode::quiet || !out_) return;
  const double iv = mode_ == ProgressMode::terminal ? term_interval_ : log_interval_;
  if (now_s - last_print_s_ >= iv) print(s, now_s, false);
}

void ProgressReporter::finish(const ProgressState& s) { finish(s, now()); }
void ProgressReporter::finish(const ProgressState& s, double now_s) {
  if (mode_ == ProgressMode::quiet || !out_) return;
  print(s, now_s, true);
}

void ProgressReporter::message(const std::string& text) {
  if (mode_ == ProgressMode::quiet) return;
  diagnosis(text);
}

void ProgressReporter::diagnosis(const std::string& text) {
  if (!out_) return;
  if (line_open_) {
    std::fprintf(out_, "\r%s\r", std::string(last_len_, ' ').c_str());
    line_open_ = false;
    last_print_s_ = -1e300;  // redraw the progress line at the next update
  }
  std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
}

}  // namespace hf::io
