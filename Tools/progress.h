// Progress of a run over frames, on stderr. On a terminal: one line redrawn
// in place with a bar, done/total, percent, rate and time left. Elsewhere (a
// log, a pipe): a line for each tenth of the frames, which a log keeps
// readable where carriage returns would pile up.
#ifndef DYNAPACK_TOOLS_PROGRESS_H_
#define DYNAPACK_TOOLS_PROGRESS_H_

#include <chrono>
#include <cstddef>
#include <string>

namespace dynapack::tools {

class Progress {
 public:
  // `what` names the work ("encode"); `quiet` shows nothing.
  Progress(std::string what, size_t total, bool quiet);
  // A bar left unfinished (an error stopped the work) gets its line ended.
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` frames of the total are finished.
  void Update(size_t done);

  // Ends the line of a bar being drawn, if any, so that a message printed to
  // stderr in the middle of the work starts on a line of its own.
  static void BreakLine();

 private:
  std::string what_;
  size_t total_;
  bool shown_, terminal_;
  std::chrono::steady_clock::time_point start_, last_drawn_;
};

}  // namespace dynapack::tools

#endif  // DYNAPACK_TOOLS_PROGRESS_H_
