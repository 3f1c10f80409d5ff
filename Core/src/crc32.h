// CRC-32 (IEEE 802.3, as zlib and PNG), guarding every chunk.
#ifndef DYNAPACK_CRC32_H_
#define DYNAPACK_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace dynapack {
// Continues `crc` (0 to start) over the bytes.
uint32_t Crc32(const void* data, size_t size, uint32_t crc = 0);
}  // namespace dynapack

#endif  // DYNAPACK_CRC32_H_
