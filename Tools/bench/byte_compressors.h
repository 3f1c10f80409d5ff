// General-purpose byte compressors used by several methods: zstd (with
// optional long-distance mode, as `zstd -19 --long`) and xz (`xz -9e`).
// Each is present only when its library was found at build time.
#ifndef DYNAPACK_TOOLS_BENCH_BYTE_COMPRESSORS_H_
#define DYNAPACK_TOOLS_BENCH_BYTE_COMPRESSORS_H_

#include <dynapack/dynapack.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dynapack::bench {

#ifdef DYNAPACK_BENCH_HAVE_ZSTD
// long_mode: long-distance matching with a 128 MiB window (zstd --long).
Result<std::vector<uint8_t>> ZstdCompress(const void* data, size_t size, int level,
                                          bool long_mode);
// Decompresses into exactly `size` bytes at `out`; anything else is an error.
Status ZstdDecompress(const std::vector<uint8_t>& in, void* out, size_t size);
// The size the frame header records (compressors given the whole input do).
Result<size_t> ZstdDecompressedSize(const std::vector<uint8_t>& in);
#endif

#ifdef DYNAPACK_BENCH_HAVE_LZMA
// Preset 9 with the extreme flag, CRC64 check: what `xz -9e` writes.
Result<std::vector<uint8_t>> XzCompress(const void* data, size_t size);
Status XzDecompress(const std::vector<uint8_t>& in, void* out, size_t size);
#endif

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_BYTE_COMPRESSORS_H_
