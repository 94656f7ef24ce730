#pragma once
/// @file
/// An output directory that appears whole or not at all (DESIGN.md decision 7): files are written
/// into a hidden sibling, and commit() swaps it into place. Destroyed uncommitted, it leaves no trace.

#include <string>

namespace wb {

/// A directory being written; `final_path` is untouched until commit().
class StagedDirectory {
 public:
  /// Creates the staging sibling of `final_path` (its parent must exist or be creatable).
  explicit StagedDirectory(std::string final_path);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Path of a file inside the staging directory.
  std::string file(const std::string& name) const;
  /// Replaces `final_path` (and whatever it held) with the staged directory.
  void commit();

 private:
  std::string final_path_;
  std::string staging_path_;
  bool committed_ = false;
};

}  // namespace wb
