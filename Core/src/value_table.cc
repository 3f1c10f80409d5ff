#include "value_table.h"

#include <algorithm>

namespace dynapack {
namespace {

// The table's own walk: every element without neighbours, so that the
// space rule predicts each by the one before.
std::vector<VertexRecord> TableRecords(size_t count) { return std::vector<VertexRecord>(count); }

ValueRule TableRule() {
  ValueRule rule;
  rule.predictor = ValuePredictor::kSpace;
  rule.rate_cap = format::kBaseRateCap;
  return rule;
}

}  // namespace

bool SparseValues(const int64_t* values, size_t count, std::vector<int64_t>* table) {
  if (count < 2) return false;
  table->assign(values, values + count);
  std::sort(table->begin(), table->end());
  table->erase(std::unique(table->begin(), table->end()), table->end());
  const uint64_t distinct = table->size();
  const uint64_t spread = uint64_t(table->back()) - uint64_t(table->front());  // modulo 2^64: no overflow
  return distinct <= count / 2 && spread / 4 >= distinct;
}

void RanksOf(const std::vector<int64_t>& table, const int64_t* values, size_t count, int64_t* ranks) {
  for (size_t i = 0; i < count; ++i)
    ranks[i] = int64_t(std::lower_bound(table.begin(), table.end(), values[i]) - table.begin());
}

Status ValuesOfRanks(const std::vector<int64_t>& table, int64_t* values, size_t count) {
  for (size_t i = 0; i < count; ++i) {
    if (uint64_t(values[i]) >= table.size()) return Status(StatusCode::kCorruptData, "a rank past its value table");
    values[i] = table[size_t(values[i])];
  }
  return Status::Ok();
}

std::vector<std::vector<uint8_t>> EncodeValueTable(const std::vector<int64_t>& table, const AttributeCoding& coding) {
  const std::vector<VertexRecord> records = TableRecords(table.size());
  AttributeCodec codec(&records, 1, coding, FloatBits::kNone);
  return codec.Encode(table.data(), nullptr, TableRule());
}

Status DecodeValueTable(const ByteSpan* streams, size_t num_streams, uint64_t count, const AttributeCoding& coding,
                        std::vector<int64_t>* table) {
  const std::vector<VertexRecord> records = TableRecords(size_t(count));
  AttributeCodec codec(&records, 1, coding, FloatBits::kNone);
  table->resize(size_t(count));
  Status s = codec.Decode(streams, num_streams, nullptr, TableRule(), table->data());
  if (!s.ok()) return Status(s.code(), "value table: " + s.message());
  for (size_t i = 1; i < table->size(); ++i)
    if (!((*table)[i - 1] < (*table)[i])) return Status(StatusCode::kCorruptData, "value table out of order");
  return Status::Ok();
}

}  // namespace dynapack
