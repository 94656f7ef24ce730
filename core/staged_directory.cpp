#include "core/staged_directory.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace wb {
namespace {

std::string unique_suffix() {
  static std::atomic<unsigned> counter{0};
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  return std::to_string(now) + "-" + std::to_string(counter++);
}

}  // namespace

StagedDirectory::StagedDirectory(std::string final_path) : final_path_(std::move(final_path)) {
  fs::path target = fs::path(final_path_).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" → "out"
  final_path_ = target.string();
  if (fs::exists(target) && !fs::is_directory(target)) {
    throw InputError("output path '" + final_path_ + "' exists and is not a directory");
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  staging_path_ = (parent / ("." + target.filename().string() + ".partial-" + unique_suffix())).string();
  if (!fs::create_directory(staging_path_, ec)) {
    throw InputError("cannot create the output directory beside '" + final_path_ + "': " + ec.message());
  }
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_path_, ec);
}

std::string StagedDirectory::file(const std::string& name) const { return (fs::path(staging_path_) / name).string(); }

void StagedDirectory::commit() {
  std::error_code ec;
  std::string old_path;
  if (fs::exists(final_path_)) {
    old_path = staging_path_ + ".old";
    fs::rename(final_path_, old_path, ec);
    if (ec) throw InputError("cannot replace '" + final_path_ + "': " + ec.message());
  }
  fs::rename(staging_path_, final_path_, ec);
  if (ec) throw InputError("cannot move the output into '" + final_path_ + "': " + ec.message());
  committed_ = true;
  if (!old_path.empty()) fs::remove_all(old_path, ec);
}

}  // namespace wb
