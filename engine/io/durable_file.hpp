// Writes that complete or leave nothing behind (docs/testing.md "Reliability"): every write,
// fsync and close is checked, a file replaces its predecessor only by a rename after it is
// complete on disk, and the directory entry is synced after the rename. Failures throw
// IoError naming the file and the system's reason; the temporary is removed.
#pragma once

#include <string>
#include <string_view>

namespace aggfit {

// Replaces `path` by `bytes` atomically: a reader (or a crash) sees the old file or the new
// one. The temporary is a unique hidden name in the same directory.
void write_file_atomically(const std::string& path, std::string_view bytes);

// fsync of a directory, so that a rename into it survives a crash. Throws IoError.
void sync_directory(const std::string& dir);

// A unique temporary name for `path` in its directory: ".NAME.PID.COUNT.tmp". Stale ones
// (of a killed run) are recognized by is_temporary_name() and removed under the run lock.
std::string temporary_name_for(const std::string& path);
bool is_temporary_name(const std::string& file_name);

}  // namespace aggfit
