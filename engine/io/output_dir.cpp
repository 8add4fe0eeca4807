#include "engine/io/output_dir.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace aggfit {
namespace fs = std::filesystem;

namespace {
std::string staging_name(const std::string& name) { return "." + name + ".partial"; }
}  // namespace

OutputDir::OutputDir(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec || !fs::is_directory(path_))
    throw std::runtime_error(path_ + ": cannot create output directory: " + ec.message());
}

OutputDir::~OutputDir() {
  if (committed_) return;
  for (const auto& n : staged_) {
    std::error_code ec;
    fs::remove(fs::path(path_) / staging_name(n), ec);
  }
}

std::string OutputDir::stage(const std::string& name) {
  staged_.push_back(name);
  return (fs::path(path_) / staging_name(name)).string();
}

std::string OutputDir::final_path(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

void OutputDir::write_text(const std::string& name, const std::string& content) {
  const std::string p = stage(name);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out) throw std::runtime_error(p + ": cannot write");
}

void OutputDir::commit() {
  for (const auto& n : staged_) {
    fs::rename(fs::path(path_) / staging_name(n), fs::path(path_) / n);
  }
  committed_ = true;
}

}  // namespace aggfit
