#pragma once

// Writing result files so that a reader never sees half of one: whole files go to a temporary
// name unique to the process and the call, then are renamed into place; row files (time
// series) end at a row boundary, unless SIGKILL cut the write in progress (the kernel may stop
// it at a page boundary; docs/results-folder.md). Failures throw std::runtime_error with the file's
// name and the operating system's reason ("No space left on device").

#include <string>

namespace ancf {

// Writes `text` to `path` atomically. On failure the temporary is removed and `path` is left
// as it was. @throws std::runtime_error
void WriteFileAtomically(const std::string& path, const std::string& text);

// A file written a row (or a few) at a time. An Append that cannot be written whole (full
// disk, file size limit) is cut back, so the file keeps only complete rows.
class RowFile {
 public:
  RowFile() = default;
  // Creates (truncates) `path`. @throws std::runtime_error
  explicit RowFile(const std::string& path);
  ~RowFile();
  RowFile(RowFile&& other) noexcept;
  RowFile& operator=(RowFile&& other) noexcept;
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;

  bool is_open() const { return fd_ >= 0; }
  // @throws std::runtime_error after cutting the file back to its last complete row.
  void Append(const std::string& rows);

 private:
  int fd_ = -1;
  long long size_ = 0;  // bytes of complete rows
  std::string path_;
};

// The operating system's text for the current errno, e.g. "No space left on device".
std::string SystemError();

}  // namespace ancf
