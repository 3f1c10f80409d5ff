#include "byte_compressors.h"

#include <string>

#ifdef DYNAPACK_BENCH_HAVE_ZSTD
#include <zstd.h>
#endif
#ifdef DYNAPACK_BENCH_HAVE_LZMA
#include <lzma.h>
#endif

namespace dynapack::bench {

#ifdef DYNAPACK_BENCH_HAVE_ZSTD
namespace {
// zstd --long uses a window of 2^27 bytes unless told otherwise.
constexpr int kZstdLongWindowLog = 27;

Status ZstdError(const char* what, size_t code) {
  return Status(StatusCode::kCorruptData,
                std::string("zstd ") + what + ": " + ZSTD_getErrorName(code));
}
}  // namespace

Result<std::vector<uint8_t>> ZstdCompress(const void* data, size_t size, int level,
                                          bool long_mode) {
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  if (!cctx) return Status(StatusCode::kIoError, "zstd: out of memory");
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
  if (long_mode) {
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_enableLongDistanceMatching, 1);
    ZSTD_CCtx_setParameter(cctx, ZSTD_c_windowLog, kZstdLongWindowLog);
  }
  std::vector<uint8_t> out(ZSTD_compressBound(size));
  const size_t written = ZSTD_compress2(cctx, out.data(), out.size(), data, size);
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(written)) return ZstdError("compress", written);
  out.resize(written);
  return out;
}

Status ZstdDecompress(const std::vector<uint8_t>& in, void* out, size_t size) {
  ZSTD_DCtx* dctx = ZSTD_createDCtx();
  if (!dctx) return Status(StatusCode::kIoError, "zstd: out of memory");
  // Frames written with --long need the decoder to accept the larger window.
  ZSTD_DCtx_setParameter(dctx, ZSTD_d_windowLogMax, kZstdLongWindowLog);
  const size_t got = ZSTD_decompressDCtx(dctx, out, size, in.data(), in.size());
  ZSTD_freeDCtx(dctx);
  if (ZSTD_isError(got)) return ZstdError("decompress", got);
  if (got != size)
    return Status(StatusCode::kCorruptData, "zstd: decompressed " + std::to_string(got) +
                                                " bytes, expected " + std::to_string(size));
  return Status::Ok();
}
Result<size_t> ZstdDecompressedSize(const std::vector<uint8_t>& in) {
  const unsigned long long size = ZSTD_getFrameContentSize(in.data(), in.size());
  if (size == ZSTD_CONTENTSIZE_UNKNOWN || size == ZSTD_CONTENTSIZE_ERROR)
    return Status(StatusCode::kCorruptData, "zstd: frame records no content size");
  return size_t(size);
}
#endif  // DYNAPACK_BENCH_HAVE_ZSTD

#ifdef DYNAPACK_BENCH_HAVE_LZMA
Result<std::vector<uint8_t>> XzCompress(const void* data, size_t size) {
  std::vector<uint8_t> out(lzma_stream_buffer_bound(size));
  size_t written = 0;
  const lzma_ret ret = lzma_easy_buffer_encode(
      9 | LZMA_PRESET_EXTREME, LZMA_CHECK_CRC64, nullptr,
      static_cast<const uint8_t*>(data), size, out.data(), &written, out.size());
  if (ret != LZMA_OK)
    return Status(StatusCode::kIoError, "xz compress failed, code " + std::to_string(ret));
  out.resize(written);
  return out;
}

Status XzDecompress(const std::vector<uint8_t>& in, void* out, size_t size) {
  uint64_t memlimit = UINT64_MAX;
  size_t in_pos = 0, out_pos = 0;
  const lzma_ret ret = lzma_stream_buffer_decode(&memlimit, 0, nullptr, in.data(), &in_pos,
                                                 in.size(), static_cast<uint8_t*>(out),
                                                 &out_pos, size);
  if (ret != LZMA_OK || out_pos != size)
    return Status(StatusCode::kCorruptData,
                  "xz decompress failed, code " + std::to_string(ret) + ", " +
                      std::to_string(out_pos) + " of " + std::to_string(size) + " bytes");
  return Status::Ok();
}
#endif  // DYNAPACK_BENCH_HAVE_LZMA

}  // namespace dynapack::bench
