#include "progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace dynapack::tools {
namespace {

// One bar is drawn at a time; this says whether its line is still open.
bool bar_line_open = false;

// Faster redraws only flicker, and cost time on a slow terminal.
constexpr double kRedrawSeconds = 0.1;
constexpr size_t kWidestBar = 30, kNarrowestBar = 10;

std::string Duration(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

size_t TerminalColumns() {
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

//   encode [#############.................] 180/400  45%  212.3 frames/s  0:01 left
std::string BarLine(const std::string& what, size_t done, size_t total, double seconds,
                    size_t columns) {
  const double rate = seconds > 0 ? double(done) / seconds : 0.0;
  const std::string timing = done == total ? "in " + Duration(seconds)
                             : rate > 0    ? Duration(double(total - done) / rate) + " left"
                                           : "--:-- left";
  const int digits = int(std::to_string(total).size());
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, " %*zu/%zu %3d%%  %.1f frames/s  %s", digits, done, total,
                int(100 * done / total), rate, timing.c_str());
  // The last column stays free: writing into it wraps some terminals, and
  // the next '\r' would then redraw on a new line.
  const size_t room = columns - 1;
  const size_t fixed = what.size() + 3 + std::char_traits<char>::length(numbers);
  const size_t bar = fixed < room ? std::min(kWidestBar, room - fixed) : 0;
  std::string line = what;
  if (bar >= kNarrowestBar) {
    const size_t filled = bar * done / total;
    line += " [" + std::string(filled, '#') + std::string(bar - filled, '.') + "]";
  }
  line += numbers;
  if (line.size() > room) line.resize(room);
  return line;
}

}  // namespace

Progress::Progress(std::string what, size_t total, bool quiet)
    : what_(std::move(what)),
      total_(total),
      shown_(!quiet && total >= 2),
      terminal_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (shown_ && terminal_) BreakLine();
}

void Progress::BreakLine() {
  if (!bar_line_open) return;
  std::fputc('\n', stderr);
  bar_line_open = false;
}

void Progress::Update(size_t done) {
  if (!shown_ || done == 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start_).count();
  if (!terminal_) {
    if (done != total_ && done * 10 / total_ == (done - 1) * 10 / total_) return;
    std::fprintf(stderr, "%s: %zu/%zu frames, %.1f frames/s\n", what_.c_str(), done, total_,
                 seconds > 0 ? double(done) / seconds : 0.0);
    return;
  }
  // The first frame draws at once (last_drawn_ starts at the clock's epoch).
  if (done != total_ && std::chrono::duration<double>(now - last_drawn_).count() < kRedrawSeconds)
    return;
  last_drawn_ = now;
  // "\033[K" clears what a longer line drawn before left on the right.
  std::fprintf(stderr, "\r%s\033[K",
               BarLine(what_, done, total_, seconds, TerminalColumns()).c_str());
  bar_line_open = true;
  if (done == total_) BreakLine();
}

}  // namespace dynapack::tools
