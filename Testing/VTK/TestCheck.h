// A soft assertion for the VTK tests (plain VTK tests, no GoogleTest): a
// failed CHECK prints where and why, counts, and the test goes on so one
// run shows every failure; main returns non-zero when Failures > 0.
#ifndef DYNAPACK_TESTING_VTK_TESTCHECK_H
#define DYNAPACK_TESTING_VTK_TESTCHECK_H

#include <vtksys/SystemTools.hxx>

#include <cstdlib>
#include <iostream>
#include <string>

namespace dynapack_test
{
inline int Failures = 0;

// The tests take one argument, a work directory, emptied first. False (after
// printing the usage) when it is missing.
inline bool FreshWorkDirectory(int argc, char* argv[], std::string* directory)
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " WORK_DIRECTORY [INPUT...]\n";
    return false;
  }
  *directory = argv[1];
  vtksys::SystemTools::RemoveADirectory(*directory);
  vtksys::SystemTools::MakeDirectory(*directory);
  return true;
}

// main's exit status from the checks so far.
inline int Verdict()
{
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "all checks passed\n";
  return EXIT_SUCCESS;
}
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
