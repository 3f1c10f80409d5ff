// The fuzz targets' assertion: a property the code must keep whatever the
// input. A broken one prints what and where, then aborts, which libFuzzer
// and the replay both report as a crash with the input that caused it.
//   FUZZ_CHECK(condition);  FUZZ_CHECK(condition, "printf format", args...);
#ifndef DYNAPACK_TESTING_FUZZ_CHECK_H_
#define DYNAPACK_TESTING_FUZZ_CHECK_H_

#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace dynapack::fuzz {

[[noreturn]] __attribute__((format(printf, 4, 5))) inline void FuzzCheckFailed(const char* file, int line,
                                                                               const char* condition,
                                                                               const char* format, ...) {
  std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed:", file, line, condition);
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
  std::fprintf(stderr, "\n");
  std::abort();
}

}  // namespace dynapack::fuzz

// The format starts with a space, so that it is never empty.
#define FUZZ_CHECK(condition, ...) \
  ((condition) ? void(0) : ::dynapack::fuzz::FuzzCheckFailed(__FILE__, __LINE__, #condition, " " __VA_ARGS__))

#endif  // DYNAPACK_TESTING_FUZZ_CHECK_H_
