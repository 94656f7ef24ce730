#pragma once
/// @file
/// An output file that appears whole or not at all (docs/conventions.md, Errors): it is written
/// under a hidden sibling name `.NAME.partial-PID`, and commit() renames it into place. Destroyed
/// uncommitted (an error, Ctrl-C), it removes the sibling and leaves an earlier file as it was.

#include <fstream>
#include <string>

namespace wb {

/// A file being written; `final_path` is untouched until commit().
class StagedFile {
 public:
  /// Opens the staging sibling of `final_path`. Throws InputError if `final_path` is empty or a
  /// directory, or its folder cannot be written.
  explicit StagedFile(std::string final_path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  /// Where to write the contents.
  std::ostream& stream() { return out_; }
  /// Closes the file and renames it to `final_path`; throws OutputError if anything was lost.
  void commit();

 private:
  std::string final_path_;
  std::string staging_path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace wb
