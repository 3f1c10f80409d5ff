// A fuzz target's LLVMFuzzerTestOneInput run on saved inputs, without
// libFuzzer: so that ctest replays the seeds and every finding kept in
// regressions/ in any build (any compiler, with sanitizers or without).
// Usage: dynapack_replay_<target> FILE_OR_FOLDER...  (folders: every file
// in them, recursively, but hidden ones). Fails when a path is missing,
// when there is no input at all (a replay of nothing tests nothing), and,
// as run_fuzzers.sh's libFuzzer runs do, when an input takes longer than
// kTimeoutSeconds or the process grows past kRssLimitMb: so that a saved
// hang or memory blow-up fails here too instead of passing slowly.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

namespace {

constexpr unsigned kTimeoutSeconds = 25;
constexpr long kRssLimitMb = 1024;

char current_input[4096];

void OnTimeout(int) {
  // Only async-signal-safe calls here.
  const char message[] = "input takes too long (a hang?): ";
  write(2, message, sizeof message - 1);
  write(2, current_input, std::strlen(current_input));
  write(2, "\n", 1);
  _exit(1);
}

long PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;  // kilobytes on Linux
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path path(argv[i]);
    if (fs::is_directory(path)) {
      for (const fs::directory_entry& e : fs::recursive_directory_iterator(path))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.') inputs.push_back(e.path());
    } else if (fs::is_regular_file(path)) {
      inputs.push_back(path);
    } else {
      std::fprintf(stderr, "no such input: %s\n", argv[i]);
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "no inputs to replay\n");
    return 2;
  }
  std::sort(inputs.begin(), inputs.end());
  std::signal(SIGALRM, OnTimeout);
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Named before it runs, so that a crash says which input it was.
    std::fprintf(stderr, "replaying %s\n", path.c_str());
    std::snprintf(current_input, sizeof current_input, "%s", path.c_str());
    alarm(kTimeoutSeconds);
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    alarm(0);
    if (PeakRssMb() > kRssLimitMb) {
      std::fprintf(stderr, "%s: the process grew to %ld MB (limit %ld): a memory blow-up\n", path.c_str(),
                   PeakRssMb(), kRssLimitMb);
      return 1;
    }
  }
  std::printf("replayed %zu inputs\n", inputs.size());
  return 0;
}
