// Format 2.12's value tables (kFeatureValueTables): an attribute frame coded
// without a reference may be stored as the ranks of its values in the
// sorted table of its distinct values, and the table.
//
// Why: the integers of a lossless float are its ordered bits, so the few
// distinct coordinates of a subdivided sphere or a grid, or the few levels
// of a field, lie far apart there, and their differences cost as many bits
// as any float's. Their ranks lie close together and are as smooth over the
// mesh as the values, so the space rule predicts them to a few units; the
// table costs one difference per distinct value.
#ifndef DYNAPACK_VALUE_TABLE_H_
#define DYNAPACK_VALUE_TABLE_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <vector>

#include "attribute_codec.h"
#include "container.h"

namespace dynapack {

// The sorted distinct values of `values` into *table, when a table could
// pay for itself: at most half as many as the values, spread over at least
// four times as many integers (denser ones rank almost as they are).
bool SparseValues(const int64_t* values, size_t count, std::vector<int64_t>* table);

// Each value's index in `table`, which holds them all.
void RanksOf(const std::vector<int64_t>& table, const int64_t* values, size_t count, int64_t* ranks);

// Back from ranks to values, in place; a rank outside the table is corrupt.
Status ValuesOfRanks(const std::vector<int64_t>& table, int64_t* values, size_t count);

// The table as a one-component attribute frame of its own, fresh models,
// each value predicted by the one before (the space rule without
// neighbours), at the base rate cap: its streams.
std::vector<std::vector<uint8_t>> EncodeValueTable(const std::vector<int64_t>& table, const AttributeCoding& coding);
// Decodes a table of `count` values; it must rise strictly.
Status DecodeValueTable(const ByteSpan* streams, size_t num_streams, uint64_t count, const AttributeCoding& coding,
                        std::vector<int64_t>* table);

}  // namespace dynapack

#endif  // DYNAPACK_VALUE_TABLE_H_
