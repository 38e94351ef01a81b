#include "campaigns/runner/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>

namespace densus::campaign {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
/// Time left at this invocation's rate: `here` of the cost done in `elapsed`, `left` to do.
std::string eta(double elapsed, double here, double left) {
  if (here <= 0.0) return "?";
  return Progress::duration(elapsed * left / here);
}
std::string eta(double seconds) { return seconds < 0.0 ? "?" : Progress::duration(seconds); }
}  // namespace

Progress::Progress(std::FILE* out, bool terminal, std::string title, double status_every)
    : out_(out),
      terminal_(terminal),
      title_(std::move(title)),
      status_every_(status_every),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

std::string Progress::duration(double s) {
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::vector<std::string> Progress::lines(const CampaignStatus& s) const {
  const double elapsed = since(start_);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %d done, %d skipped, %d failed, %zu running, %d waiting | %3.0f%% | "
                "elapsed %s, ETA %s",
                title_.c_str(), s.finished, s.skipped, s.failed, s.running.size(), s.waiting,
                100.0 * s.fraction, duration(elapsed).c_str(),
                eta(elapsed, s.fraction_here, 1.0 - s.fraction).c_str());
  std::vector<std::string> v = {buf};
  for (const RunningPoint& r : s.running) {
    const double f = r.strain_total > 0.0 ? r.strain_done / r.strain_total : 0.0;
    if (r.phase == "shear" && r.strain_total > 0.0)
      std::snprintf(buf, sizeof buf, "  %s  strain %.2f / %.2f %3.0f%%  ETA %-7s %s", r.id.c_str(),
                    r.strain_done, r.strain_total, 100.0 * f, eta(r.phase_eta).c_str(),
                    r.label.c_str());
    else if (r.phase == "dilation" && r.strain_total > 0.0)
      std::snprintf(buf, sizeof buf, "  %s  dilating %.2f / %.2f, ETA %s of the dilation  %s",
                    r.id.c_str(), r.strain_done, r.strain_total, eta(r.phase_eta).c_str(),
                    r.label.c_str());
    else  // compressing the packing, or resuming: no strain yet
      std::snprintf(buf, sizeof buf, "  %s  preparing (%s)          %s", r.id.c_str(),
                    duration(r.seconds).c_str(), r.label.c_str());
    v.push_back(buf);
  }
  return v;
}

void Progress::clear() {
  if (terminal_ && drawn_ > 0) std::fprintf(out_, "\x1b[%dF\x1b[J", drawn_);
  drawn_ = 0;
}

void Progress::event(const std::string& line) {
  clear();
  std::fprintf(out_, "%s\n", line.c_str());
  if (terminal_) update(last_);
  std::fflush(out_);
}

void Progress::update(const CampaignStatus& status) {
  last_ = status;
  if (terminal_) {
    clear();
    // Lines cut to the terminal's width: a wrapped line would break the redraw.
    winsize w{};
    const std::size_t width =
        ioctl(fileno(out_), TIOCGWINSZ, &w) == 0 && w.ws_col > 1 ? w.ws_col - 1 : 159;
    const std::vector<std::string> v = lines(status);
    for (const std::string& l : v) std::fprintf(out_, "%s\x1b[K\n", l.substr(0, width).c_str());
    drawn_ = static_cast<int>(v.size());
  } else if (since(last_print_) >= status_every_) {
    for (const std::string& l : lines(status)) std::fprintf(out_, "%s\n", l.c_str());
    last_print_ = std::chrono::steady_clock::now();
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (!terminal_) {
    for (const std::string& l : lines(last_)) std::fprintf(out_, "%s\n", l.c_str());
  }
  drawn_ = 0;  // keep the final block on screen
  std::fflush(out_);
}

}  // namespace densus::campaign
