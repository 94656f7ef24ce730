#include "core/staged_directory.hpp"


#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

/// The files the staged outputs of these tests consist of.
const std::vector<std::string> kOutputs = {"truth.csv", "metrics.json", "shared.csv", "partial.csv", "new.csv", "a.txt"};

/// Writes `text` as file `name` of the staged directory.
void put(const StagedDirectory& staged, const std::string& name, const std::string& text) {
  staged.write(name, [&](std::ostream& out) { out << text; });
}

/// The id of a process that has ended (a child that exited at once and was reaped).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

}  // namespace

TEST_CASE("a staging folder left by a dead process is removed by the next writer", "[staged_directory]") {
  // A run killed before it could clean up (SIGKILL, power loss) leaves ".out.partial-PID-N" behind.
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  const std::string dead = ".out.partial-" + std::to_string(dead_pid()) + "-0";
  fs::create_directories(scratch.path() / dead / "deep");
  write_text(scratch.path() / dead / "deep" / "truth.csv", "half a run");
  fs::create_directories(scratch.path() / (dead + ".old"));  // the kept copy of an interrupted commit
  // Not ours to remove: a live process's staging (this one's), another output's, and other hidden folders.
  const std::string live = ".out.partial-" + std::to_string(::getpid()) + "-999999";
  const std::string other = ".other.partial-" + std::to_string(dead_pid()) + "-0";
  for (const std::string& keep : {live, other, std::string(".out.partial-notapid-0"), std::string(".git")}) {
    fs::create_directories(scratch.path() / keep);
  }
  StagedDirectory staged(final_dir.string(), kOutputs);
  put(staged, "a.txt", "a");
  staged.commit();
  const auto names = list(scratch.path());
  CHECK(std::find(names.begin(), names.end(), dead) == names.end());
  CHECK(std::find(names.begin(), names.end(), dead + ".old") == names.end());
  std::vector<std::string> kept = {".git", live, other, ".out.partial-notapid-0", "out"};
  std::sort(kept.begin(), kept.end());
  CHECK(names == kept);
}

TEST_CASE("an output directory that cannot be listed is refused, not replaced", "[staged_directory]") {
  // A folder that cannot be listed is not known to be empty: it must be refused, never replaced.
  ScratchDir scratch;
  const fs::path locked = scratch.path() / "locked";
  fs::create_directories(locked);
  write_text(locked / "thesis.tex", "years of work");
  fs::permissions(locked, fs::perms::owner_all);  // 0700: nobody but its owner may list it
  const auto try_replace = [&] {
    try {
      StagedDirectory staged(locked.string(), kOutputs);
      staged.commit();
      return std::string("replaced");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  std::string outcome;
  if (::geteuid() == 0) {  // root lists anything: ask as the unprivileged user "nobody", in a child
    int pipe_fd[2];
    REQUIRE(::pipe(pipe_fd) == 0);
    const pid_t child = ::fork();
    if (child == 0) {
      ::close(pipe_fd[0]);
      const bool dropped = ::setgid(65534) == 0 && ::setuid(65534) == 0;
      const std::string text = dropped ? try_replace() : "could not drop privileges";
      (void)!::write(pipe_fd[1], text.data(), text.size());
      ::_exit(0);
    }
    ::close(pipe_fd[1]);
    char buffer[512];
    ssize_t n = 0;
    while ((n = ::read(pipe_fd[0], buffer, sizeof buffer)) > 0) outcome.append(buffer, static_cast<std::size_t>(n));
    ::close(pipe_fd[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
  } else {
    fs::permissions(locked, fs::perms::none);
    outcome = try_replace();
  }
  fs::permissions(locked, fs::perms::owner_all);
  CHECK_THAT(outcome, Catch::Contains("cannot list the output directory") && Catch::Contains(locked.string()));
  CHECK(read_text(locked / "thesis.tex") == "years of work");
}

TEST_CASE("staged files appear in the final directory only after commit", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "run_0001";
  StagedDirectory staged(final_dir.string(), kOutputs);
  put(staged, "truth.csv", "t_s,speed_mps\n0,0\n");
  put(staged, "metrics.json", "{}");
  CHECK_FALSE(fs::exists(final_dir));
  const auto names = list(scratch.path());
  REQUIRE(names.size() == 1);
  CHECK(names.front().rfind(".run_0001.partial-", 0) == 0);  // a hidden sibling, so rename stays on one filesystem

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
    StagedDirectory staged(final_dir.string(), kOutputs);
    std::ofstream half = staged.open("partial.csv");
    half << "half a file";
    CHECK(list(scratch.path()).size() == 1);  // the hidden staging sibling exists while writing
  }
  CHECK_FALSE(fs::exists(final_dir));
  CHECK(list(scratch.path()).empty());  // neither the final directory nor a hidden ".out.partial-*"
}

TEST_CASE("an uncommitted staged directory leaves an earlier output untouched", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  fs::create_directories(final_dir);
  write_text(final_dir / "metrics.json", "old");
  {
    StagedDirectory staged(final_dir.string(), kOutputs);
    put(staged, "new.csv", "new");
    CHECK(list(final_dir) == std::vector<std::string>{"metrics.json"});
  }
  CHECK(list(final_dir) == std::vector<std::string>{"metrics.json"});
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

TEST_CASE("commit replaces an earlier output of the same kind", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "out";
  fs::create_directories(final_dir);
  write_text(final_dir / "metrics.json", "old");
  write_text(final_dir / "shared.csv", "old version");
  StagedDirectory staged(final_dir.string(), kOutputs);
  put(staged, "shared.csv", "new version");
  staged.commit();
  CHECK(list(final_dir) == std::vector<std::string>{"shared.csv"});
  CHECK(read_text(final_dir / "shared.csv") == "new version");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});  // the ".old" copy is removed
}

TEST_CASE("a directory that is not an earlier output is never replaced", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path precious = scratch.path() / "home";
  fs::create_directories(precious);
  write_text(precious / "thesis.tex", "years of work");
  CHECK_THROWS_WITH(StagedDirectory(precious.string(), kOutputs),
                    Catch::Contains(precious.string()) && Catch::Contains("thesis.tex"));
  CHECK(read_text(precious / "thesis.tex") == "years of work");
  CHECK(list(scratch.path()) == std::vector<std::string>{"home"});
  CHECK_THROWS_WITH(StagedDirectory(".", kOutputs), Catch::Contains("working directory"));
  CHECK_THROWS_WITH(StagedDirectory("..", kOutputs), Catch::Contains("working directory"));
  CHECK_THROWS_WITH(StagedDirectory("", kOutputs), Catch::Contains("empty"));
}

TEST_CASE("an earlier output with a file added by hand is not replaced", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  fs::create_directories(run);
  write_text(run / "metrics.json", "{}");
  write_text(run / "my_notes.txt", "keep");
  CHECK_THROWS_WITH(StagedDirectory(run.string(), kOutputs), Catch::Contains("my_notes.txt"));
  CHECK(read_text(run / "my_notes.txt") == "keep");
}

TEST_CASE("a symbolic link as output path is refused", "[staged_directory]") {
  ScratchDir scratch;
  fs::create_directories(scratch.path() / "real");
  fs::create_directory_symlink(scratch.path() / "real", scratch.path() / "link");
  CHECK_THROWS_WITH(StagedDirectory((scratch.path() / "link").string(), kOutputs), Catch::Contains("symbolic link"));
}

TEST_CASE("an empty existing directory is filled", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path empty = scratch.path() / "out";
  fs::create_directories(empty);
  StagedDirectory staged(empty.string(), kOutputs);
  put(staged, "a.txt", "a");
  staged.commit();
  CHECK(read_text(empty / "a.txt") == "a");
}

TEST_CASE("a trailing slash names the same directory", "[staged_directory]") {
  ScratchDir scratch;
  StagedDirectory staged((scratch.path() / "out").string() + "/", kOutputs);
  put(staged, "a.txt", "a");
  staged.commit();
  CHECK(read_text(scratch.path() / "out" / "a.txt") == "a");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

TEST_CASE("a missing parent directory is created", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path final_dir = scratch.path() / "study" / "runs" / "0001";
  StagedDirectory staged(final_dir.string(), kOutputs);
  put(staged, "a.txt", "a");
  staged.commit();
  CHECK(read_text(final_dir / "a.txt") == "a");
}

TEST_CASE("a path that is an existing regular file throws InputError", "[staged_directory]") {
  ScratchDir scratch;
  const fs::path file = scratch.path() / "out";
  write_text(file, "precious");
  CHECK_THROWS_AS(StagedDirectory(file.string(), kOutputs), InputError);
  CHECK_THROWS_WITH(StagedDirectory(file.string(), kOutputs),
                    Catch::Contains(file.string()) && Catch::Contains("not a directory"));
  CHECK(read_text(file) == "precious");
  CHECK(list(scratch.path()) == std::vector<std::string>{"out"});
}

}  // namespace wb
