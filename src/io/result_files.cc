#include "ancf/io/result_files.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

namespace ancf {
namespace {

// Writes all of `size` bytes, retrying short writes and EINTR (a signal handler may run).
bool WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      if (written == 0) errno = EIO;
      return false;
    }
    data += written;
    size -= static_cast<size_t>(written);
  }
  return true;
}

// "dir/.name.tmp-<pid>-<n>": unique per process and call, hidden, in the target's folder so
// the rename stays within one file system.
std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  const size_t slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return folder + "." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

[[noreturn]] void Fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("cannot " + what + " " + path + ": " + SystemError());
}

}  // namespace

std::string SystemError() {
  return std::strerror(errno);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = TemporaryName(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) Fail("create", path);
  const bool written = WriteAll(fd, text.data(), text.size());
  const int saved = errno;
  if (::close(fd) != 0 || !written) {
    if (!written) errno = saved;
    const std::string reason = SystemError();
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot write " + path + ": " + reason);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = SystemError();
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + reason);
  }
}

RowFile::RowFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) Fail("create", path);
}

RowFile::~RowFile() {
  if (fd_ >= 0) ::close(fd_);
}

RowFile::RowFile(RowFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), size_(other.size_), path_(std::move(other.path_)) {}

RowFile& RowFile::operator=(RowFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    path_ = std::move(other.path_);
  }
  return *this;
}

void RowFile::Append(const std::string& rows) {
  if (WriteAll(fd_, rows.data(), rows.size())) {
    size_ += static_cast<long long>(rows.size());
    return;
  }
  const std::string reason = SystemError();
  // Cut back to the last complete row: the write may have stored part of this one.
  if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
  throw std::runtime_error("cannot write " + path_ + ": " + reason);
}

}  // namespace ancf
