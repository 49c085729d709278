#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/errors.hpp"

namespace dembreak {
namespace {

std::string folder_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/// Creates and removes an empty file in `folder`; the errno of the failure, or 0.
int probe(const std::string& folder) {
  const std::string p = (std::filesystem::path(folder) / (".dembreak-probe." + std::to_string(::getpid()))).string();
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  ::close(fd);
  ::unlink(p.c_str());
  return 0;
}

}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  if (target_.empty()) throw InputError("output path is empty");
  const auto parent = std::filesystem::path(target_).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(target_ + ": output folder " + parent.string() + " does not exist");
  temp_ = target_ + ".tmp." + std::to_string(::getpid());
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);  // an unnamed file vanishes with its last descriptor
  if (!committed_) std::remove(temp_.c_str());  // also a file another program wrote at temp_path()
}

void AtomicFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (named_) std::remove(temp_.c_str());
  named_ = false;
}

void AtomicFile::write(std::string_view bytes) {
  discard();
  // An unnamed file in the target's folder (O_TMPFILE, Linux >= 3.11 on ext4, xfs, btrfs, tmpfs):
  // a kill during the write or the sync leaves nothing on disk, not even a temporary name. Where
  // the file system cannot, a named temporary file.
  fd_ = ::open(folder_of(target_).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw RunError(target_ + ": cannot create " + temp_ + ": " + std::strerror(errno));
    named_ = true;
  }
  auto fail = [&](const char* what) {
    const int err = errno;
    discard();
    throw RunError(target_ + ": " + what + ": " + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ::ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed");
    if (n == 0) {  // cannot happen for a regular file; do not loop forever if it does
      errno = EIO;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  // On disk before the rename, so that the final name never points at missing data after a crash.
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail("sync failed");
  if (named_) {
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) fail("close failed");
  }
}

void AtomicFile::commit() {
  if (fd_ >= 0 && !named_) {
    // The unnamed file gets its temporary name only now, a moment before the rename. linkat by
    // /proc/self/fd needs no privilege; AT_EMPTY_PATH is the fallback where /proc is missing.
    std::remove(temp_.c_str());  // a leftover of an earlier process with this pid
    const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, temp_.c_str(), AT_SYMLINK_FOLLOW) != 0 &&
        ::linkat(fd_, "", AT_FDCWD, temp_.c_str(), AT_EMPTY_PATH) != 0) {
      const int err = errno;
      discard();
      throw RunError(target_ + ": cannot name " + temp_ + ": " + std::strerror(err));
    }
    named_ = true;
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) {
      const int err = errno;
      discard();
      throw RunError(target_ + ": close failed: " + std::strerror(err));
    }
  }
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw RunError(target_ + ": cannot rename " + temp_ + " into place: " + std::strerror(errno));
  committed_ = true;
}

void write_text_atomic(const std::string& path, const std::string& text) {
  AtomicFile out(path);
  out.write(text);
  out.commit();
}

void check_output_path(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("output path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a folder, not a file");
  const std::string folder = folder_of(path);
  if (!fs::exists(folder, ec)) throw InputError(path + ": output folder " + folder + " does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(path + ": " + folder + " is not a folder");
  if (const int err = probe(folder))
    throw InputError(path + ": cannot write in the output folder " + folder + ": " + std::strerror(err));
}

void check_output_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) throw InputError(folder + ": exists and is not a folder");
    if (const int err = probe(folder)) throw InputError(folder + ": cannot write in this folder: " + std::strerror(err));
    return;
  }
  fs::path ancestor = fs::path(folder).parent_path();
  while (!ancestor.empty() && !fs::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  const std::string a = ancestor.empty() ? std::string(".") : ancestor.string();
  if (!fs::is_directory(a, ec)) throw InputError(folder + ": cannot be created: " + a + " is not a folder");
  if (const int err = probe(a)) throw InputError(folder + ": cannot be created in " + a + ": " + std::strerror(err));
}

}  // namespace dembreak
