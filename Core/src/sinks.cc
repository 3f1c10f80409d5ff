#include <dynapack/dynapack.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#ifdef _WIN32
#include <io.h>
#else
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace dynapack {
namespace {

constexpr char kPartialSuffix[] = ".partial";
constexpr size_t kPartialTagDigits = 8;  // NAME.<8 hex>.partial

// NAME.<8 hex>.partial, as Open names the temporary file of NAME.
bool IsPartialOf(const std::string& candidate, const std::string& name) {
  const size_t suffix = sizeof kPartialSuffix - 1;
  if (candidate.size() != name.size() + 1 + kPartialTagDigits + suffix) return false;
  if (candidate.compare(0, name.size(), name) != 0 || candidate[name.size()] != '.') return false;
  for (size_t i = 0; i < kPartialTagDigits; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(candidate[name.size() + 1 + i]))) return false;
  return candidate.compare(candidate.size() - suffix, suffix, kPartialSuffix) == 0;
}

// Pushes the file's bytes to the device.
Status SyncFile(std::FILE* file, const std::string& path) {
  if (std::fflush(file) != 0)
    return Status(StatusCode::kIoError, "write to '" + path + "' failed: " + std::strerror(errno));
#ifdef _WIN32
  const bool synced = _commit(_fileno(file)) == 0;
#else
  const bool synced = fsync(fileno(file)) == 0;
#endif
  if (!synced) return Status(StatusCode::kIoError, "cannot sync '" + path + "': " + std::strerror(errno));
  return Status::Ok();
}

#ifndef _WIN32
// The directory of `path` and the name in it.
void SplitPath(const std::string& path, std::string* directory, std::string* name) {
  const size_t slash = path.rfind('/');
  *directory = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  *name = slash == std::string::npos ? path : path.substr(slash + 1);
}

int64_t ModifiedNanoseconds(const struct stat& s) {
#ifdef __APPLE__
  return int64_t(s.st_mtimespec.tv_sec) * 1000000000 + s.st_mtimespec.tv_nsec;
#else
  return int64_t(s.st_mtim.tv_sec) * 1000000000 + s.st_mtim.tv_nsec;
#endif
}
#endif

// Makes a rename (or creation) of `path` in its directory durable.
Status SyncDirectoryOf(const std::string& path) {
#ifndef _WIN32  // Windows cannot sync a directory (NTFS journals its renames)
  std::string directory, name;
  SplitPath(path, &directory, &name);
  const int fd = open(directory.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return Status::Ok();  // unreadable directory: the rename stays as durable as it can
  const bool synced = fsync(fd) == 0 || errno == EINVAL || errno == ENOTSUP;  // not every file system syncs directories
  const int error = errno;
  close(fd);
  if (!synced)
    return Status(StatusCode::kIoError, "cannot sync the directory of '" + path + "': " + std::strerror(error));
#endif
  return Status::Ok();
}

// Removes the temporary files (NAME.<8 hex>.partial) that earlier writers
// of `path` left behind, once a new `path` is in place.
void RemoveStalePartials(const std::string& path, int64_t begun_at) {
#ifndef _WIN32  // Windows keeps files open elsewhere, and has no flock: nothing removed
  std::string directory, name;
  SplitPath(path, &directory, &name);
  DIR* listing = opendir(directory.c_str());
  if (!listing) return;
  while (const dirent* entry = readdir(listing)) {
    if (!IsPartialOf(entry->d_name, name)) continue;
    const std::string partial = directory + "/" + entry->d_name;
    const int fd = open(partial.c_str(), O_RDONLY | O_NOFOLLOW);
    if (fd < 0) continue;
    struct stat s;
    // Stale: no writer holds its lock (its process is gone) and it was last
    // written before this file was begun. A writer still running keeps it.
    if (flock(fd, LOCK_EX | LOCK_NB) == 0 && fstat(fd, &s) == 0 && S_ISREG(s.st_mode) &&
        ModifiedNanoseconds(s) < begun_at)
      unlink(partial.c_str());
    close(fd);
  }
  closedir(listing);
#endif
}

}  // namespace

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
    std::snprintf(suffix, sizeof suffix, ".%0*x%s", int(kPartialTagDigits), unsigned(rd()), kPartialSuffix);
    sink->write_path_ = path + suffix;
  }
  sink->file_ = std::fopen(sink->write_path_.c_str(), "wb");
  if (!sink->file_)
    return Status(StatusCode::kIoError,
                  "cannot create '" + sink->write_path_ + "': " + std::strerror(errno));
#ifndef _WIN32
  if (atomic) {
    // Held until the rename: another writer's commit leaves a locked
    // temporary file alone (see RemoveStalePartials).
    flock(fileno(sink->file_), LOCK_EX | LOCK_NB);
    struct stat created;
    if (fstat(fileno(sink->file_), &created) == 0) sink->opened_at_ = ModifiedNanoseconds(created);
  }
#endif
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
  // The bytes reach the disk before the name does: a crash after the rename
  // finds the whole file, never a short one under the final name.
  Status s = SyncFile(file_, write_path_);
  if (s.ok() && atomic_) {
#ifdef _WIN32
    const bool closed_ok = std::fclose(file_) == 0;  // Windows renames no open file
    file_ = nullptr;
    if (!closed_ok) return Status(StatusCode::kIoError, "closing '" + write_path_ + "' failed");
#endif
    // Renamed while still open and locked (POSIX), so no other writer's
    // cleanup of stale temporary files can take it before the rename.
    if (std::rename(write_path_.c_str(), final_path_.c_str()) != 0)
      s = Status(StatusCode::kIoError, "cannot rename '" + write_path_ + "' to '" + final_path_ +
                                           "': " + std::strerror(errno));
  }
  if (file_) {
    const bool closed_ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (s.ok() && !closed_ok) s = Status(StatusCode::kIoError, "closing '" + write_path_ + "' failed");
  }
  if (!s.ok()) return s;
  committed_ = true;
  if (!(s = SyncDirectoryOf(final_path_)).ok()) return s;
  if (atomic_) RemoveStalePartials(final_path_, opened_at_);
  return Status::Ok();
}

}  // namespace dynapack
