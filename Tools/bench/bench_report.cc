#include "bench_report.h"

#include <algorithm>
#include <cmath>

#include "codecs.h"

namespace dynapack::bench {
namespace {

bool IsDynapack(const BenchRow& row) { return row.method.rfind("dynapack-", 0) == 0; }
bool IsDeltaBaseline(const BenchRow& row) { return row.method.rfind("delta-", 0) == 0; }

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// JSON has no infinity or NaN.
std::string JsonNumber(double value) {
  return std::isfinite(value) ? Format("%.9g", value) : "null";
}

}  // namespace

void PrintTable(const BenchSummary& summary, const std::vector<BenchRow>& rows, std::FILE* out) {
  std::fprintf(out, "input: %s\n", summary.input.c_str());
  std::fprintf(out,
               "%u vertices, %u triangles, %u frames (from frame %u), bbox diagonal %.6g, "
               "speeds: median of %d runs\n",
               summary.num_vertices, summary.num_triangles, summary.num_frames,
               summary.first_frame, summary.bbox_diagonal, summary.runs);
  for (const std::string& skipped : summary.skipped)
    std::fprintf(out, "skipped: %s\n", skipped.c_str());

  const std::vector<std::string> header = {"method", "setting", "bytes",    "bpc",
                                           "bpvf",   "max err", "max %diag", "rms",
                                           "KG",     "enc Mv/s", "dec Mv/s"};
  std::vector<std::vector<std::string>> cells;
  for (const BenchRow& row : rows) {
    if (!row.failure.empty()) {
      cells.push_back({row.method, row.setting, "FAILED: " + row.failure});
      continue;
    }
    cells.push_back({row.method, row.setting, std::to_string(row.bytes),
                     Format("%.3f", row.bpc), Format("%.3f", row.bpvf),
                     Format("%.3e", row.max_error),
                     Format("%.5f", row.max_error_percent_of_diagonal),
                     Format("%.3e", row.rms_error), Format("%.4f", row.kg_error),
                     Format("%.2f", row.encode_mvps), Format("%.2f", row.decode_mvps)});
  }
  std::vector<size_t> width(header.size());
  for (size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& line : cells)
    if (line.size() == header.size())
      for (size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
  // Text columns left-aligned, numbers right-aligned.
  auto print_line = [&](const std::vector<std::string>& line) {
    for (size_t c = 0; c < line.size(); ++c) {
      const bool last_cell = c + 1 == line.size();
      const int w = last_cell && line.size() != header.size() ? 0 : int(width[c]);
      std::fprintf(out, c < 2 ? "%-*s" : "%*s", w, line[c].c_str());
      std::fputs(last_cell ? "\n" : "  ", out);
    }
  };
  print_line(header);
  size_t total = 0;
  for (size_t w : width) total += w + 2;
  std::fprintf(out, "%s\n", std::string(total - 2, '-').c_str());
  for (const auto& line : cells) print_line(line);
}

void PrintJson(const std::vector<BenchRow>& rows, std::FILE* out) {
  std::fputs("[\n", out);
  for (size_t i = 0; i < rows.size(); ++i) {
    const BenchRow& r = rows[i];
    std::fprintf(out, "  {\"method\": %s, \"setting\": %s, \"lossy\": %s",
                 JsonString(r.method).c_str(), JsonString(r.setting).c_str(),
                 r.lossy ? "true" : "false");
    if (!r.failure.empty()) {
      std::fprintf(out, ", \"failure\": %s}", JsonString(r.failure).c_str());
    } else {
      std::fprintf(out,
                   ", \"bytes\": %llu, \"bpc\": %s, \"bpvf\": %s, \"max_error\": %s, "
                   "\"max_error_percent_of_diagonal\": %s, \"rms_error\": %s, "
                   "\"kg_error\": %s, \"encode_mvps\": %s, \"decode_mvps\": %s}",
                   static_cast<unsigned long long>(r.bytes), JsonNumber(r.bpc).c_str(),
                   JsonNumber(r.bpvf).c_str(), JsonNumber(r.max_error).c_str(),
                   JsonNumber(r.max_error_percent_of_diagonal).c_str(),
                   JsonNumber(r.rms_error).c_str(), JsonNumber(r.kg_error).c_str(),
                   JsonNumber(r.encode_mvps).c_str(), JsonNumber(r.decode_mvps).c_str());
    }
    std::fputs(i + 1 < rows.size() ? ",\n" : "\n", out);
  }
  std::fputs("]\n", out);
}

void PrintPieceCost(const std::vector<BenchRow>& rows, const std::vector<int>& pieces, std::FILE* out) {
  std::fprintf(out, "\n| method | setting |");
  for (int p : pieces) std::fprintf(out, " %d piece%s |", p, p > 1 ? "s" : "");
  std::fprintf(out, "\n|---|---|");
  for (size_t k = 0; k < pieces.size(); ++k) std::fprintf(out, "---:|");
  std::fprintf(out, "\n");
  for (const BenchRow& one : rows) {
    if (!IsDynapack(one) || !one.failure.empty() || one.setting.find(" pieces") != std::string::npos) continue;
    std::fprintf(out, "| %s | %s |", one.method.c_str(), one.setting.c_str());
    for (int p : pieces) {
      const std::string setting = one.setting + PiecesSuffix(p);
      const auto at = std::find_if(rows.begin(), rows.end(), [&](const BenchRow& r) {
        return r.method == one.method && r.setting == setting && r.failure.empty();
      });
      if (at == rows.end()) std::fprintf(out, " failed |");
      else if (p == 1) std::fprintf(out, " %llu |", static_cast<unsigned long long>(at->bytes));
      else
        std::fprintf(out, " %llu (%.3fx) |", static_cast<unsigned long long>(at->bytes),
                     double(at->bytes) / double(one.bytes));
    }
    std::fprintf(out, "\n");
  }
}

bool CheckAcceptance(const std::vector<BenchRow>& rows, std::FILE* out) {
  bool all_beaten = true;
  int peers = 0;
  std::fprintf(out, "acceptance: each lossy peer setting needs a dynapack setting with an "
                    "equal or smaller max error and fewer bytes\n");
  for (const BenchRow& peer : rows) {
    if (IsDynapack(peer) || IsDeltaBaseline(peer) || !peer.lossy) continue;
    ++peers;
    if (!peer.failure.empty()) {
      std::fprintf(out, "  NOT CHECKED  %s %s: the peer failed (%s)\n", peer.method.c_str(),
                   peer.setting.c_str(), peer.failure.c_str());
      all_beaten = false;
      continue;
    }
    // The smallest Dynapack setting at least as accurate as the peer.
    const BenchRow* best = nullptr;
    for (const BenchRow& ours : rows)
      if (IsDynapack(ours) && ours.failure.empty() && ours.max_error <= peer.max_error &&
          (!best || ours.bytes < best->bytes))
        best = &ours;
    const bool beaten = best && best->bytes < peer.bytes;
    all_beaten = all_beaten && beaten;
    std::fprintf(out, "  %-10s  %s %s: %llu bytes, max err %.3e", beaten ? "BEATEN" : "NOT BEATEN",
                 peer.method.c_str(), peer.setting.c_str(),
                 static_cast<unsigned long long>(peer.bytes), peer.max_error);
    if (best) {
      std::fprintf(out, "  vs %s %s: %llu bytes (%.2fx %s), max err %.3e\n",
                   best->method.c_str(), best->setting.c_str(),
                   static_cast<unsigned long long>(best->bytes),
                   beaten ? double(peer.bytes) / double(best->bytes)
                          : double(best->bytes) / double(peer.bytes),
                   beaten ? "smaller" : "larger", best->max_error);
    } else {
      std::fprintf(out, "  vs no dynapack setting this accurate (add higher --bits)\n");
    }
  }
  std::fprintf(out, "acceptance: %s (%d lossy peer settings)\n",
               all_beaten ? "PASS" : "FAIL", peers);
  return all_beaten;
}

}  // namespace dynapack::bench
