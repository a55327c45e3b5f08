#include "ancf/io/run_folder.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>
#include <vector>

#include <nlohmann/json.hpp>

#include <ancf/input_error.h>
#include <ancf/io/result_files.h>

#include "common/format.h"

namespace ancf {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = ".ancf-run";  // says: this folder is a run's, replace it freely
constexpr const char* kReserve = ".ancf-reserve";
// Room kept for the final summary.json on a full disk: a summary is a few KiB; tmpfs and ext4
// allocate in 4 KiB pages.
constexpr off_t kReserveBytes = 32 * 1024;

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string HostName() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

[[noreturn]] void Refuse(const std::string& message) {
  throw InputError("output", message);
}

// An entry of `folder` that shows it is not an earlier run's folder, or "" when it is one (or
// is empty). Folders of runs before the marker existed are known by their file types.
std::string ForeignEntry(const fs::path& folder) {
  if (fs::exists(folder / kMarker)) return "";
  bool has_summary = false;
  std::string first;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string(), type = entry.path().extension().string();
    has_summary = has_summary || name == "summary.json" || name == "modes.json";
    if (first.empty()) first = name;
    const bool result = entry.is_directory() ? name == "vtk"
                                             : type == ".csv" || type == ".json" || type == ".pvd" || type == ".png" ||
                                                   name.find(".tmp") != std::string::npos;
    if (!result) return name;
  }
  return first.empty() || has_summary ? "" : first;
}

// Leftovers of runs killed while swapping folders: ".<name>.new-*" and ".<name>.old-*".
void RemoveLeftovers(const fs::path& parent, const std::string& name) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(parent, error)) {
    const std::string entry_name = entry.path().filename().string();
    if (entry_name.rfind("." + name + ".new-", 0) == 0 || entry_name.rfind("." + name + ".old-", 0) == 0) {
      fs::remove_all(entry.path(), error);
    }
  }
}

void Reserve(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int error = fd < 0 ? errno : ::posix_fallocate(fd, 0, kReserveBytes);
  if (fd >= 0) ::close(fd);
  if (error != 0) {
    errno = error;
    throw std::runtime_error("cannot reserve room for the summary in " + path + ": " + SystemError());
  }
}

// Moves `fresh` into place at `target`: one atomic exchange where the file system has it,
// else two renames (a run killed between them leaves the old folder as ".<name>.old-<pid>",
// which the next run removes).
void SwapIn(const fs::path& fresh, const fs::path& target, const fs::path& old) {
  std::error_code error;
  if (!fs::exists(target)) {
    fs::rename(fresh, target);
    return;
  }
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(fresh, error);
    return;
  }
  fs::rename(target, old);
  fs::rename(fresh, target);
  fs::remove_all(old, error);
}

// Files of the folder (summary.json aside) with their sizes; subfolders as counts.
nlohmann::ordered_json FileList(const fs::path& folder) {
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  std::vector<fs::directory_entry> entries{fs::directory_iterator(folder), fs::directory_iterator()};
  std::sort(entries.begin(), entries.end());
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (name == "summary.json" || name == kMarker || name == kReserve) continue;
    if (!entry.is_directory()) {
      files[name] = entry.file_size();
      continue;
    }
    std::uintmax_t count = 0, bytes = 0;
    for (const fs::directory_entry& inner : fs::recursive_directory_iterator(entry.path())) {
      if (inner.is_regular_file()) ++count, bytes += inner.file_size();
    }
    files[name + "/"] = {{"files", count}, {"bytes", bytes}};
  }
  return files;
}

// The run's record: who runs it, since when (and, once it ended, how).
nlohmann::ordered_json RunRecord(const std::string& state, const std::string& command, const std::string& started) {
  return {{"state", state}, {"pid", ::getpid()}, {"host", HostName()}, {"command", command}, {"started_utc", started}};
}

// Refuses a folder that is not a run's, builds a fresh one beside it with the marker, the
// "running" summary and the reserve, and swaps it in.
void OpenFresh(const fs::path& folder, const nlohmann::ordered_json& record) {
  const std::string shown = Quote(folder.string());
  if (fs::is_symlink(folder)) Refuse(shown + " is a symbolic link; give the folder it points to");
  if (fs::exists(folder) && !fs::is_directory(folder)) Refuse(shown + " exists and is not a folder");
  RemoveLeftovers(folder.parent_path(), folder.filename().string());
  std::error_code ignored;
  fs::remove(folder / kReserve, ignored);  // a killed run's room: on a small disk the new one needs it
  if (fs::exists(folder)) {
    const std::string foreign = ForeignEntry(folder);
    if (!foreign.empty()) {
      Refuse(shown + " holds " + Quote(foreign) +
             ", which is not an ancf run's file: a run replaces its folder whole, so give an empty or new "
             "folder, or an earlier run's");
    }
  }
  const std::string suffix = std::to_string(::getpid());
  const fs::path parent = folder.parent_path(), name = folder.filename();
  const fs::path fresh = parent / ("." + name.string() + ".new-" + suffix);
  const std::string unfinished = "the run has not finished: while process " + std::to_string(::getpid()) + " on " +
                                 record["host"].get<std::string>() +
                                 " runs, it is still going; if it no longer runs, it was killed before it "
                                 "could finish, and the other files here hold what it wrote until then";
  nlohmann::ordered_json summary;
  summary["status"] = "running";
  summary["message"] = unfinished;
  summary["run"] = record;
  // The writers' summary keeps this record (io/summary_file.h), so it says the same there.
  summary["run"]["detail"] = unfinished;
  try {
    fs::create_directory(fresh);
    WriteFileAtomically((fresh / kMarker).string(), record.dump() + "\n");
    WriteFileAtomically((fresh / "summary.json").string(), summary.dump(2) + "\n");
    Reserve((fresh / kReserve).string());
    SwapIn(fresh, folder, parent / ("." + name.string() + ".old-" + suffix));
  } catch (const std::exception& error) {
    std::error_code ignored;
    fs::remove_all(fresh, ignored);
    Refuse("cannot start a run in " + shown + ": " + error.what());
  }
}

}  // namespace

const char* EndName(RunFolder::End end) {
  switch (end) {
    case RunFolder::End::kFinished: return "finished";
    case RunFolder::End::kInterrupted: return "interrupted";
    case RunFolder::End::kOutputError: return "output_error";
    case RunFolder::End::kBadInput: return "bad_input";
  }
  return "unknown";
}

RunFolder::RunFolder(const std::string& directory, const std::string& command)
    : directory_(directory), command_(command), started_(UtcNow()) {
  const fs::path target = fs::absolute(directory).lexically_normal();
  const fs::path folder = target.has_filename() ? target : target.parent_path();
  parent_ = folder.parent_path().string();
  name_ = folder.filename().string();
  if (name_.empty() || name_ == "." || name_ == "..") Refuse(Quote(directory) + " names no folder");
  std::error_code error;
  fs::create_directories(parent_, error);
  if (error) Refuse("cannot create directory " + Quote(directory) + ": " + error.message());

  const std::string lock = parent_ + "/." + name_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) Refuse("cannot create directory " + Quote(directory) + ": " + SystemError());
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream holder(lock);
    std::string who((std::istreambuf_iterator<char>(holder)), std::istreambuf_iterator<char>());
    ::close(lock_fd_);
    lock_fd_ = -1;
    Refuse(Quote(directory) + " is in use by another run (" + (who.empty() ? "starting" : who) +
           "); wait for it to end, or choose another folder");
  }
  const std::string holder =
      "process " + std::to_string(::getpid()) + " on " + HostName() + " since " + started_ + ": " + command_;
  // Without its note the lock still holds; a refused run then only says "starting".
  const bool noted = ::ftruncate(lock_fd_, 0) == 0 && ::pwrite(lock_fd_, holder.data(), holder.size(), 0) >= 0;
  (void)noted;
  try {
    OpenFresh(folder, RunRecord("running", command_, started_));
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void RunFolder::Finish(End end, const std::string& detail, int exit_code) {
  const fs::path folder = fs::path(parent_) / name_;
  std::error_code ignored;
  fs::remove(folder / kReserve, ignored);  // its room is the summary's now
  nlohmann::ordered_json summary;
  {
    std::ifstream file(folder / "summary.json");
    summary = nlohmann::ordered_json::parse(file, nullptr, false);
  }
  if (summary.is_discarded() || summary.value("status", "") == "running") {
    // The writers left no summary of their own (a modes run without loads, or a write failed).
    summary = {{"status", end == End::kFinished ? "converged" : EndName(end)}, {"message", detail}};
  }
  nlohmann::ordered_json record = RunRecord(EndName(end), command_, started_);
  if (!detail.empty()) record["detail"] = detail;
  record["exit_code"] = exit_code;
  record["ended_utc"] = UtcNow();
  record["files"] = FileList(folder);
  summary["run"] = record;
  WriteFileAtomically((folder / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace ancf
