#include "core/staged_directory.hpp"


#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace wb {
namespace {

/// An empty scratch directory per test, removed afterwards. Each test builds its output inside it,
using ScratchDir = test::TempDir;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Names in a directory, hidden ones included, sorted.
std::vector<std::string> list(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("staged files appear in the final directory only after commit", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "run_0001";
  StagedDirectory staged(final_dir.string());
  const fs::path truth = staged.file("truth.csv");
  CHECK(truth.parent_path() != final_dir);
  CHECK(truth.parent_path().parent_path() == scratch.path());  // a sibling, so rename stays on one filesystem
  write_text(truth, "t_s,speed_mps\n0,0\n");
  write_text(staged.file("metrics.json"), "{}");
  CHECK_FALSE(fs::exists(final_dir));

  staged.commit();
  REQUIRE(fs::is_directory(final_dir));
  CHECK(list(final_dir) == std::vector<std::string>{"metrics.json", "truth.csv"});
  CHECK(read_text(final_dir / "truth.csv") == "t_s,speed_mps\n0,0\n");
  CHECK(list(scratch.path()) == std::vector<std::string>{"run_0001"});  // no staging sibling left
}

TEST_CASE("an uncommitted staged directory leaves nothing behind", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  {
    StagedDirectory staged(final_dir.string());
    write_text(staged.file("partial.csv"), "half a file");
    fs::create_directories(fs::path(staged.file("sub")) / "deeper");
    CHECK(list(scratch.path()).size() == 1);  // the hidden staging sibling exists while writing
  }
  CHECK_FALSE(fs::exists(final_dir));
  CHECK(list(scratch.path()).empty());  // neither the final directory nor a hidden ".out.partial-*"
}

TEST_CASE("an uncommitted staged directory leaves an existing directory untouched", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  fs::create_directories(final_dir);
  write_text(final_dir / "old.csv", "old");
  {
    StagedDirectory staged(final_dir.string());
    write_text(staged.file("new.csv"), "new");
    CHECK(list(final_dir) == std::vector<std::string>{"old.csv"});
  }
  CHECK(list(final_dir) == std::vector<std::string>{"old.csv"});
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

TEST_CASE("commit replaces an existing directory's contents", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  fs::create_directories(final_dir / "old_sub");
  write_text(final_dir / "old.csv", "old");
  write_text(final_dir / "shared.csv", "old version");
  StagedDirectory staged(final_dir.string());
  write_text(staged.file("shared.csv"), "new version");
  staged.commit();
  CHECK(list(final_dir) == std::vector<std::string>{"shared.csv"});
  CHECK(read_text(final_dir / "shared.csv") == "new version");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});  // the ".old" copy is removed
}

TEST_CASE("a trailing slash names the same directory", "[staged_directory]") {
  ScratchDir scratch;
  StagedDirectory staged((scratch.path() / "out").string() + "/");
  write_text(staged.file("a.txt"), "a");
  staged.commit();
  CHECK(read_text(scratch.path() / "out" / "a.txt") == "a");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

TEST_CASE("a missing parent directory is created", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "study" / "runs" / "0001";
  StagedDirectory staged(final_dir.string());
  write_text(staged.file("a.txt"), "a");
  staged.commit();
  CHECK(read_text(final_dir / "a.txt") == "a");
}

TEST_CASE("a path that is an existing regular file throws InputError", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path file = scratch.path() / "out";
  write_text(file, "precious");
  CHECK_THROWS_AS(StagedDirectory(file.string()), InputError);
  CHECK_THROWS_WITH(StagedDirectory(file.string()), Catch::Contains(file.string()) &&
                                                        Catch::Contains("not a directory"));
  CHECK(read_text(file) == "precious");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

}  // namespace wb
