// The measurements of one method and setting, and the ways dynapack-bench
// reports them: an aligned table, a JSON array, and the acceptance verdict.
#ifndef DYNAPACK_TOOLS_BENCH_BENCH_REPORT_H_
#define DYNAPACK_TOOLS_BENCH_BENCH_REPORT_H_

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace dynapack::bench {

struct BenchRow {
  std::string method, setting;
  bool lossy = true;
  std::string failure;  // non-empty: the method failed and the numbers are unset
  uint64_t bytes = 0;
  double bpc = 0, bpvf = 0;
  double max_error = 0, max_error_percent_of_diagonal = 0;
  double rms_error = 0, kg_error = 0;
  double encode_mvps = 0, decode_mvps = 0;
};

struct BenchSummary {
  std::string input;
  uint32_t num_vertices = 0, num_triangles = 0, num_frames = 0;
  uint32_t first_frame = 0;  // of the slice, in the input's frame list
  double bbox_diagonal = 0;
  int runs = 0;
  std::vector<std::string> skipped;
};

void PrintTable(const BenchSummary& summary, const std::vector<BenchRow>& rows, std::FILE* out);
// One JSON array of objects, one per row.
void PrintJson(const std::vector<BenchRow>& rows, std::FILE* out);

// The size cost of pieces: for every Dynapack setting run at one piece,
// its bytes at each of `pieces` and their ratio to one piece (settings of P
// pieces end with ", P pieces"). Markdown, one row a setting.
void PrintPieceCost(const std::vector<BenchRow>& rows, const std::vector<int>& pieces, std::FILE* out);

// The acceptance rule of issue 4: every lossy peer setting (delta baselines
// excluded) is beaten when some Dynapack setting with an equal or smaller max
// error takes fewer bytes. Prints one verdict line per peer setting and
// returns whether all are beaten.
bool CheckAcceptance(const std::vector<BenchRow>& rows, std::FILE* out);

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_BENCH_REPORT_H_
