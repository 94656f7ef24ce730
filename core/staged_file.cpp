#include "core/staged_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace wb {

StagedFile::StagedFile(std::string final_path) : final_path_(std::move(final_path)) {
  require_input(!final_path_.empty(), "the output file name is empty");
  std::error_code ec;
  require_input(!fs::is_directory(final_path_, ec), "output path '" + final_path_ + "' is a directory; expected a file name");
  const fs::path target(final_path_);
  staging_path_ = (target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
  out_.open(staging_path_, std::ios::binary | std::ios::trunc);
  require_input(out_.is_open(), "cannot write the output file '" + final_path_ + "' (does its folder exist?)");
}

StagedFile::~StagedFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(staging_path_, ec);
}

void StagedFile::commit() {
  out_.close();
  if (out_.fail()) throw OutputError("writing '" + final_path_ + "' failed (disk full?)");
  std::error_code ec;
  fs::rename(staging_path_, final_path_, ec);
  if (ec) throw OutputError("cannot rename the finished output to '" + final_path_ + "': " + ec.message());
  committed_ = true;
}

}  // namespace wb
