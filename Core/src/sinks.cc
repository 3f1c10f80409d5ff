#include <dynapack/dynapack.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

namespace dynapack {

Status MemorySink::Write(const void* data, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  bytes_.insert(bytes_.end(), p, p + size);
  return Status::Ok();
}

Result<std::unique_ptr<FileSink>> FileSink::Open(const std::string& path, bool atomic) {
  std::unique_ptr<FileSink> sink(new FileSink());
  sink->final_path_ = path;
  sink->atomic_ = atomic;
  sink->write_path_ = path;
  if (atomic) {
    // A name of our own beside the target, so the final rename stays on the
    // same file system.
    std::random_device rd;
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, ".%08x.partial", unsigned(rd()));
    sink->write_path_ = path + suffix;
  }
  sink->file_ = std::fopen(sink->write_path_.c_str(), "wb");
  if (!sink->file_)
    return Status(StatusCode::kIoError,
                  "cannot create '" + sink->write_path_ + "': " + std::strerror(errno));
  return sink;
}

FileSink::~FileSink() {
  if (file_) std::fclose(file_);
  if (atomic_ && !committed_) std::remove(write_path_.c_str());
}

Status FileSink::Write(const void* data, size_t size) {
  if (!file_) return Status(StatusCode::kIoError, "'" + final_path_ + "' is closed");
  if (size && std::fwrite(data, 1, size, file_) != size)
    return Status(StatusCode::kIoError,
                  "write to '" + write_path_ + "' failed: " + std::strerror(errno));
  return Status::Ok();
}

Status FileSink::Flush() {
  if (!atomic_ && file_ && std::fflush(file_) != 0)
    return Status(StatusCode::kIoError, "flush of '" + write_path_ + "' failed");
  return Status::Ok();
}

Status FileSink::Commit() {
  if (!file_) return Status(StatusCode::kIoError, "'" + final_path_ + "' is closed");
  const bool closed_ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!closed_ok) return Status(StatusCode::kIoError, "closing '" + write_path_ + "' failed");
  if (atomic_ && std::rename(write_path_.c_str(), final_path_.c_str()) != 0)
    return Status(StatusCode::kIoError, "cannot rename '" + write_path_ + "' to '" +
                                            final_path_ + "': " + std::strerror(errno));
  committed_ = true;
  return Status::Ok();
}

}  // namespace dynapack
