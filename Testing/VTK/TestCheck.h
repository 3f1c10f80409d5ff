// A soft assertion for the VTK tests (plain VTK tests, no GoogleTest): a
// failed CHECK prints where and why, counts, and the test goes on so one
// run shows every failure; main returns non-zero when Failures > 0.
#ifndef DYNAPACK_TESTING_VTK_TESTCHECK_H
#define DYNAPACK_TESTING_VTK_TESTCHECK_H

#include <iostream>

namespace dynapack_test
{
inline int Failures = 0;
}

#define CHECK(condition, message)                                                                  \
  do                                                                                               \
  {                                                                                                \
    if (!(condition))                                                                              \
    {                                                                                              \
      std::cerr << __FILE__ << ":" << __LINE__ << ": FAILED " #condition ": " << message << "\n"; \
      ++dynapack_test::Failures;                                                                   \
    }                                                                                              \
  } while (false)

#endif
