#include "io/atomic_output.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tsp {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A fresh folder per test, removed with everything in it afterwards.
class AtomicOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    root_ = fs::temp_directory_path() /
            ("tsp_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
             std::to_string(std::random_device{}()));
    ASSERT_TRUE(fs::create_directories(root_));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  static void put(const fs::path& p, const std::string& content) {
    std::ofstream(p, std::ios::binary) << content;
  }
  static std::string get(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  using Names = std::vector<std::string>;
  // The folder's entries, sorted.
  static Names names_in(const fs::path& dir) {
    Names names;
    for (const auto& e : fs::directory_iterator(dir))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path root_;
};

TEST_F(AtomicOutput, CommitMakesEveryFileAppearAtOnce) {
  const fs::path dir = root_ / "run1";
  {
    OutputSet out(dir);
    EXPECT_TRUE(fs::is_directory(dir));
    out.stage("track.csv", "t,pe\n0,1\n");
    out.stage("summary.json", "{}");
    // Staged files are temporaries: nothing under the final names yet.
    EXPECT_FALSE(fs::exists(out.path_of("track.csv")));
    EXPECT_FALSE(fs::exists(out.path_of("summary.json")));
    out.commit();
  }
  EXPECT_EQ(get(dir / "track.csv"), "t,pe\n0,1\n");
  EXPECT_EQ(get(dir / "summary.json"), "{}");
  // No temporaries left behind.
  EXPECT_EQ(names_in(dir), (Names{"summary.json", "track.csv"}));
}

TEST_F(AtomicOutput, CommitReplacesExistingOutputs) {
  put(root_ / "track.csv", "old content that is longer than the new one");
  OutputSet out(root_);
  out.stage("track.csv", "new");
  EXPECT_EQ(get(root_ / "track.csv"), "old content that is longer than the new one");
  out.commit();
  EXPECT_EQ(get(root_ / "track.csv"), "new");
}

TEST_F(AtomicOutput, ExceptionBeforeCommitLeavesNothing) {
  const fs::path dir = root_ / "run2";
  try {
    OutputSet out(dir);
    out.stage("track.csv", "data");
    out.stage("summary.json", "{}");
    throw std::runtime_error("filter diverged");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(dir));  // the folder it created is gone too
  EXPECT_TRUE(names_in(root_).empty());
}

// Fails today: OutputSet remembers only that it created `dir`, so of
// a/b/c it removes c and leaves a/b behind. The fix needs a member in
// atomic_output.hpp (see the io module report); enable it with that fix.
TEST_F(AtomicOutput, ExceptionBeforeCommitRemovesNestedFoldersItCreated) {
  try {
    OutputSet out(root_ / "a" / "b" / "c");
    out.stage("track.csv", "data");
    throw std::runtime_error("stop");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(names_in(root_), Names{});
}

TEST_F(AtomicOutput, ExceptionBeforeCommitKeepsAnExistingFolderAndItsFiles) {
  put(root_ / "track.csv", "previous run");
  try {
    OutputSet out(root_);
    out.stage("track.csv", "this run");
    out.stage("new.csv", "this run");
    throw std::runtime_error("stop");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::is_directory(root_));
  EXPECT_EQ(get(root_ / "track.csv"), "previous run");
  EXPECT_EQ(names_in(root_), (Names{"track.csv"}));
}

TEST_F(AtomicOutput, OutputEqualToInputIsRefused) {
  const fs::path input = root_ / "log.csv";
  put(input, "t,pe,pn\n0,1,2\n");
  {
    OutputSet out(root_, {input});
    try {
      out.stage("log.csv", "overwritten");
      ADD_FAILURE() << "no OutputError";
    } catch (const OutputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("would replace the input"));
    }
    out.stage("track.csv", "fine");
    out.commit();
  }
  EXPECT_EQ(get(input), "t,pe,pn\n0,1,2\n");
  EXPECT_EQ(get(root_ / "track.csv"), "fine");

  // The same file spelled another way is still the input.
  const fs::path other_spelling = root_ / "." / "sub" / ".." / "log.csv";
  fs::create_directories(root_ / "sub");
  EXPECT_THROW(write_file_atomically(other_spelling, "overwritten", {input}), OutputError);
  EXPECT_THROW(write_file_atomically(input, "overwritten", {other_spelling}), OutputError);
  EXPECT_EQ(get(input), "t,pe,pn\n0,1,2\n");

  // The input file given as the output folder.
  try {
    OutputSet out(input, {input});
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is the input file"));
  }
  EXPECT_EQ(get(input), "t,pe,pn\n0,1,2\n");
}

TEST_F(AtomicOutput, FolderThatCannotBeCreatedIsAnOutputError) {
  // Tests may run as root, which ignores permission bits; a path under a
  // regular file cannot be created by anyone.
  const fs::path file = root_ / "somefile";
  put(file, "x");
  try {
    OutputSet out(file / "out");
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), StartsWith((file / "out").string() + ": cannot create output folder"));
  }
  EXPECT_THROW(write_file_atomically(file / "out.csv", "x"), OutputError);
  EXPECT_THROW(write_file_atomically(root_ / "missing" / "out.csv", "x"), OutputError);
  // An existing file where the folder should be.
  try {
    OutputSet out(file);
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exists and is not a folder"));
  }
  EXPECT_THROW(OutputSet(fs::path()), OutputError);
  EXPECT_EQ(get(file), "x");
  EXPECT_EQ(names_in(root_), (Names{"somefile"}));
}

TEST_F(AtomicOutput, WriteFileAtomicallyReplacesContentWhole) {
  const fs::path path = root_ / "summary.json";
  const std::string big(200000, 'x');
  write_file_atomically(path, big);
  EXPECT_EQ(get(path), big);
  write_file_atomically(path, "short");
  EXPECT_EQ(get(path), "short");  // no tail of the longer content
  write_file_atomically(path, "");
  EXPECT_EQ(get(path), "");
  EXPECT_EQ(names_in(root_), (Names{"summary.json"}));
  EXPECT_THROW(write_file_atomically(root_, "x"), OutputError);  // a folder, not a file
}

TEST_F(AtomicOutput, ReadFileReadsBytesAndNamesMissingFiles) {
  const fs::path path = root_ / "bytes.bin";
  const std::string content("a\r\nb\0c\xff", 7);
  put(path, content);
  EXPECT_EQ(read_file(path), content);
  put(path, "");
  EXPECT_EQ(read_file(path), "");
  try {
    read_file(root_ / "nope.csv");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (root_ / "nope.csv").string() + ": no such file");
  }
  EXPECT_THROW(read_file(root_), InputError);
}

TEST_F(AtomicOutput, SameFileSeesThroughSpellings) {
  put(root_ / "a.csv", "a");
  put(root_ / "b.csv", "b");
  EXPECT_TRUE(same_file(root_ / "a.csv", root_ / "." / "a.csv"));
  EXPECT_FALSE(same_file(root_ / "a.csv", root_ / "b.csv"));
  fs::create_symlink(root_ / "a.csv", root_ / "link.csv");
  EXPECT_TRUE(same_file(root_ / "link.csv", root_ / "a.csv"));
  // Files that do not exist yet compare by their normalised path.
  EXPECT_TRUE(same_file(root_ / "new.csv", root_ / "x" / ".." / "new.csv"));
  EXPECT_FALSE(same_file(root_ / "new.csv", root_ / "other.csv"));
}

// Chunks of a streamed output land whole at commit, not before, and an
// abandoned set leaves no trace.
TEST_F(AtomicOutput, AppendedChunksAppearWholeOnlyAtCommit) {
  const fs::path dir = root_ / "run";
  {
    OutputSet out(dir);
    out.append("track.csv", "t,pe\n");
    out.append("summary.json", "{}");
    out.append("track.csv", "1,2\n");
    out.append("track.csv", "3,4\n");
    EXPECT_FALSE(fs::exists(dir / "track.csv"));
    out.commit();
  }
  EXPECT_EQ(get(dir / "track.csv"), "t,pe\n1,2\n3,4\n");
  EXPECT_EQ(get(dir / "summary.json"), "{}");
  EXPECT_EQ(names_in(dir), (Names{"summary.json", "track.csv"}));
  {
    OutputSet out(dir);
    out.append("track.csv", "half a file");
    // No commit: as if the run failed part way.
  }
  EXPECT_EQ(get(dir / "track.csv"), "t,pe\n1,2\n3,4\n");
  EXPECT_EQ(names_in(dir), (Names{"summary.json", "track.csv"}));
}

TEST_F(AtomicOutput, StagingAFileTwiceIsRefused) {
  OutputSet out(root_ / "run");
  out.stage("a.csv", "1");
  EXPECT_THROW(out.append("a.csv", "2"), OutputError);
}

}  // namespace
}  // namespace tsp
