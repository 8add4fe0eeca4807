#include "engine/io/output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "engine/core/errors.hpp"
#include "engine/io/durable_file.hpp"

namespace aggfit {
namespace fs = std::filesystem;

namespace {

constexpr const char* kLockName = ".aggfit.lock";

// What a killed run (of this version or an earlier one) can leave in its output directory.
bool is_leftover(const std::string& n) {
  if (n == kLockName) return false;
  const auto ends = [&](const char* s) {
    const std::size_t k = std::strlen(s);
    return n.size() > k && n.compare(n.size() - k, k, s) == 0;
  };
  return (n[0] == '.' && ends(".partial")) || is_temporary_name(n) || n == "journal.h5.tmp" ||
         n == "target.h5.tmp";
}

}  // namespace

OutputDir::OutputDir(std::string path, Lock lock) : path_(std::move(path)) {
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec || !fs::is_directory(path_))
    throw IoError(path_ + ": cannot create output directory" +
                  (ec ? ": " + ec.message() : std::string(": a file of that name exists")));
  if (lock == Lock::kNone) return;
  const std::string lock_path = (fs::path(path_) / kLockName).string();
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (lock_fd_ < 0)
    throw IoError(path_ + ": cannot write in the output directory: " + std::strerror(errno));
  const int how = lock == Lock::kWait ? LOCK_EX : LOCK_EX | LOCK_NB;
  int rc;
  while ((rc = ::flock(lock_fd_, how)) != 0 && errno == EINTR) {
  }
  if (rc != 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK)
      throw IoError(path_ +
                    ": another aggfit run is writing to this directory (wait for it with "
                    "--wait, or choose another -o)");
    throw IoError(path_ + ": cannot lock the output directory: " + std::strerror(err));
  }
  for (const auto& e : fs::directory_iterator(path_, ec)) {
    const std::string n = e.path().filename().string();
    if (is_leftover(n) && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
}

OutputDir::~OutputDir() {
  if (!committed_)
    for (const auto& n : staged_) {
      std::error_code ec;
      fs::remove(staging_path(n), ec);
    }
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::string OutputDir::staging_path(const std::string& name) const {
  return (fs::path(path_) / ("." + name + "." + std::to_string(::getpid()) + ".partial")).string();
}

std::string OutputDir::stage(const std::string& name) {
  staged_.push_back(name);
  return staging_path(name);
}

std::string OutputDir::final_path(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

void OutputDir::write_text(const std::string& name, const std::string& content) {
  write_file_atomically(stage(name), content);
}

void OutputDir::commit() {
  for (const auto& n : staged_) {
    const std::string from = staging_path(n);
    if (::rename(from.c_str(), final_path(n).c_str()) != 0)
      throw IoError(final_path(n) + ": cannot put the file in place: " + std::strerror(errno));
  }
  committed_ = true;
  sync_directory(path_);
}

}  // namespace aggfit
