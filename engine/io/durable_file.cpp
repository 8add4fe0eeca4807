#include "engine/io/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "engine/core/errors.hpp"

namespace aggfit {
namespace fs = std::filesystem;

namespace {

// An OutputDir staging name ".NAME.PID.partial" is shown as the file it becomes, NAME.
std::string shown(const std::string& path) {
  const fs::path p(path);
  const std::string n = p.filename().string();
  const std::string suffix = ".partial";
  if (n.size() < suffix.size() + 3 || n[0] != '.' ||
      n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0)
    return path;
  const std::string core = n.substr(1, n.size() - 1 - suffix.size());  // NAME.PID
  const std::size_t dot = core.find_last_of('.');
  if (dot == std::string::npos || dot + 1 == core.size() ||
      core.find_first_not_of("0123456789", dot + 1) != std::string::npos)
    return path;
  return (p.parent_path() / core.substr(0, dot)).string();
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw IoError(shown(path) + ": " + what + ": " + std::strerror(err));
}

std::string parent_of(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

}  // namespace

std::string temporary_name_for(const std::string& path) {
  static std::atomic<unsigned long> count{0};
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + "." + std::to_string(::getpid()) + "." +
                           std::to_string(count.fetch_add(1)) + ".tmp";
  return (p.parent_path() / name).string();
}

bool is_temporary_name(const std::string& n) {
  return n.size() > 5 && n[0] == '.' && n.compare(n.size() - 4, 4, ".tmp") == 0;
}

void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(dir, "cannot open directory", errno);
  // Some file systems cannot sync a directory (EINVAL): the rename is then as durable as
  // they make it.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    fail(dir, "cannot sync directory", err);
  }
  ::close(fd);
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = temporary_name_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "cannot create file", errno);
  auto abandon = [&](const char* what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) abandon("cannot write", n < 0 ? errno : ENOSPC);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("cannot write (sync)", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot write (close)", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot replace", err);
  }
  sync_directory(parent_of(path));
}

}  // namespace aggfit
