#pragma once
/// @file
/// A fresh temporary directory for a test, removed afterwards.

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace wb::test {

/// A directory under the system temp folder that lives as long as the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("wb_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The directory.
  const std::filesystem::path& path() const { return path_; }
  /// Path of `name` inside the directory.
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

#ifdef WB_SOURCE_LIBRARY_DIR
/// The shipped library folder (scenarios/library) of the source tree.
inline std::string library_dir() { return WB_SOURCE_LIBRARY_DIR; }
#endif

}  // namespace wb::test
