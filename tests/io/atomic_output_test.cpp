#include "io/atomic_output.hpp"
#include "io/read_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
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
    // The folder itself appears with its files, not before.
    EXPECT_FALSE(fs::exists(dir));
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

// The mapped reading of a log gives read_file()'s bytes and its errors,
// a pipe included (it cannot be mapped: read as read_file() does).
TEST_F(AtomicOutput, MappedFileReadsWhatReadFileReads) {
  const fs::path path = root_ / "bytes.bin";
  const std::string content("a\r\nb\0c\xff", 7);
  put(path, content);
  EXPECT_EQ(MappedFile(path).text(), content);
  put(path, "");
  EXPECT_EQ(MappedFile(path).text(), "");
  try {
    MappedFile m(root_ / "nope.csv");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (root_ / "nope.csv").string() + ": no such file");
  }
  EXPECT_THROW(MappedFile m(root_), InputError);
  const fs::path fifo = root_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo) << "t,pe,pn\n0,1,2\n"; });
  const MappedFile piped(fifo);
  writer.join();
  EXPECT_EQ(piped.text(), "t,pe,pn\n0,1,2\n");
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

// A file written by another library (a video writer) goes to a reserved
// temporary with the output's extension, and lands with the staged ones.
TEST_F(AtomicOutput, ReservedFileAppearsAtCommitAndGoesWithoutIt) {
  const fs::path dir = root_ / "run";
  {
    OutputSet out(dir);
    const fs::path temp = out.reserve("overlay.avi");
    // In the hidden folder staged beside the output folder.
    EXPECT_EQ(temp.parent_path().parent_path(), root_);
    EXPECT_THAT(temp.parent_path().filename().string(), StartsWith(".run.tmp-"));
    EXPECT_EQ(temp.extension(), ".avi");  // writers pick the container from it
    EXPECT_FALSE(fs::exists(temp));       // the writer makes it
    put(temp, "frames");
    out.stage("track.csv", "t,pe\n");
    EXPECT_FALSE(fs::exists(dir / "overlay.avi"));
    out.commit();
  }
  EXPECT_EQ(get(dir / "overlay.avi"), "frames");
  EXPECT_EQ(names_in(dir), (Names{"overlay.avi", "track.csv"}));
  {
    OutputSet out(dir);
    put(out.reserve("overlay.avi"), "frames of a run that failed");
    // No commit.
  }
  EXPECT_EQ(get(dir / "overlay.avi"), "frames");
  EXPECT_EQ(names_in(dir), (Names{"overlay.avi", "track.csv"}));
}

TEST_F(AtomicOutput, ReservingAnInputOrANameTwiceIsRefused) {
  const fs::path input = root_ / "clip.avi";
  put(input, "video");
  OutputSet out(root_, {input});
  try {
    out.reserve("clip.avi");
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("would replace the input"));
  }
  out.reserve("overlay.avi");
  EXPECT_THROW(out.reserve("overlay.avi"), OutputError);
  EXPECT_THROW(out.stage("overlay.avi", "x"), OutputError);
  EXPECT_THROW(out.stage("./overlay.avi", "x"), OutputError);  // the same file spelled otherwise
  EXPECT_EQ(get(input), "video");
}

TEST_F(AtomicOutput, ReservedFileNeverWrittenFailsTheCommitAndLeavesNothing) {
  put(root_ / "track.csv", "old");
  {
    OutputSet out(root_);
    out.stage("track.csv", "new");
    out.reserve("overlay.avi");
    try {
      out.commit();
      ADD_FAILURE() << "no OutputError";
    } catch (const OutputError& e) {
      EXPECT_THAT(e.what(), StartsWith((root_ / "overlay.avi").string() + ": was never written"));
    }
  }
  EXPECT_EQ(get(root_ / "track.csv"), "old");
  EXPECT_EQ(names_in(root_), (Names{"track.csv"}));
}

// A rename failing part way through the commit (here onto a folder in the
// way) puts back every file the earlier renames replaced.
TEST_F(AtomicOutput, ARenameFailingPartWayPutsTheOldFilesBack) {
  put(root_ / "a.csv", "old a");
  put(root_ / "c.csv", "old c");
  fs::create_directories(root_ / "b.csv");
  put(root_ / "b.csv" / "keep.txt", "in the way");
  {
    OutputSet out(root_);
    out.stage("a.csv", "new a");
    put(out.reserve("a.avi"), "new video");
    out.stage("b.csv", "new b");
    out.stage("c.csv", "new c");
    try {
      out.commit();
      ADD_FAILURE() << "no OutputError";
    } catch (const OutputError& e) {
      EXPECT_THAT(e.what(), StartsWith((root_ / "b.csv").string() + ": cannot move into place: "));
    }
    EXPECT_EQ(get(root_ / "a.csv"), "old a");  // a.csv was renamed in before b.csv failed
    EXPECT_FALSE(fs::exists(root_ / "a.avi"));
  }
  EXPECT_EQ(get(root_ / "a.csv"), "old a");
  EXPECT_EQ(get(root_ / "c.csv"), "old c");
  EXPECT_EQ(get(root_ / "b.csv" / "keep.txt"), "in the way");
  EXPECT_EQ(names_in(root_ / "b.csv"), (Names{"keep.txt"}));
  // No new file, temporary or backup left.
  EXPECT_EQ(names_in(root_), (Names{"a.csv", "b.csv", "c.csv"}));
}

TEST_F(AtomicOutput, ACommitThatReplacesFilesLeavesNoBackups) {
  put(root_ / "a.csv", "old a");
  fs::create_symlink(root_ / "missing", root_ / "dangling.csv");
  {
    OutputSet out(root_);
    out.stage("a.csv", "new a");
    out.stage("dangling.csv", "new link target");
    out.commit();
  }
  EXPECT_EQ(get(root_ / "a.csv"), "new a");
  EXPECT_FALSE(fs::is_symlink(root_ / "dangling.csv"));  // the link is replaced, as by a rename
  EXPECT_EQ(get(root_ / "dangling.csv"), "new link target");
  EXPECT_EQ(names_in(root_), (Names{"a.csv", "dangling.csv"}));
}

// Outputs in different folders, named by their own paths, are one set.
TEST_F(AtomicOutput, OutputsInSeveralFoldersAppearTogetherOrNotAtAll) {
  fs::create_directories(root_ / "logs");
  fs::create_directories(root_ / "videos");
  put(root_ / "logs" / "x.csv", "old log");
  {
    OutputSet out = OutputSet::in_existing_folders();
    out.stage((root_ / "logs" / "x.csv").string(), "new log");
    put(out.reserve((root_ / "videos" / "y.avi").string()), "video");
    EXPECT_EQ(out.path_of((root_ / "videos" / "y.avi").string()), root_ / "videos" / "y.avi");
    out.commit();
  }
  EXPECT_EQ(get(root_ / "logs" / "x.csv"), "new log");
  EXPECT_EQ(get(root_ / "videos" / "y.avi"), "video");
  EXPECT_EQ(names_in(root_ / "videos"), (Names{"y.avi"}));

  fs::create_directories(root_ / "logs" / "z.csv");  // in the way
  {
    OutputSet out = OutputSet::in_existing_folders();
    put(out.reserve((root_ / "videos" / "y.avi").string()), "second video");
    out.stage((root_ / "logs" / "x.csv").string(), "second log");
    out.stage((root_ / "logs" / "z.csv").string(), "fails");
    EXPECT_THROW(out.commit(), OutputError);
    // A folder that does not exist is not made.
    EXPECT_THROW(out.stage((root_ / "missing" / "w.csv").string(), "x"), OutputError);
  }
  EXPECT_EQ(get(root_ / "logs" / "x.csv"), "new log");
  EXPECT_EQ(get(root_ / "videos" / "y.avi"), "video");
  EXPECT_EQ(names_in(root_ / "videos"), (Names{"y.avi"}));
  EXPECT_EQ(names_in(root_ / "logs"), (Names{"x.csv", "z.csv"}));
  EXPECT_EQ(names_in(root_), (Names{"logs", "videos"}));
}

// Sets made at once on several threads get temporaries of their own.
TEST_F(AtomicOutput, TemporaryNamesDifferAcrossThreads) {
  constexpr int kThreads = 4, kEach = 50;
  std::vector<std::vector<std::string>> temps(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < kEach; ++k) {
        OutputSet out(root_);
        temps[i].push_back(out.reserve("overlay.avi").string());
      }
    });
  for (auto& t : threads)
    t.join();
  std::set<std::string> distinct;
  for (const auto& v : temps)
    distinct.insert(v.begin(), v.end());
  EXPECT_EQ(distinct.size(), std::size_t(kThreads * kEach));
}

// A set of outputs named by their own paths may make their folders; the
// folders it made go again when it is not committed, nested ones too.
TEST_F(AtomicOutput, MakeFolderOfMakesMissingFoldersAndRemovesThemWithoutCommit) {
  const std::string config = (root_ / "new" / "t.toml").string();
  const std::string table = (root_ / "new" / "sub" / "t.csv").string();
  {
    OutputSet out = OutputSet::in_existing_folders();
    out.make_folder_of(config);
    out.make_folder_of(table);
    EXPECT_TRUE(fs::is_directory(root_ / "new" / "sub"));
    out.stage(config, "config");
  }
  EXPECT_EQ(names_in(root_), Names{});
  {
    OutputSet out = OutputSet::in_existing_folders();
    out.make_folder_of(config);
    out.make_folder_of(table);
    out.stage(config, "config");
    out.stage(table, "table");
    out.commit();
  }
  EXPECT_EQ(get(config), "config");
  EXPECT_EQ(get(table), "table");

  put(root_ / "file", "x");
  OutputSet out = OutputSet::in_existing_folders();
  try {
    out.make_folder_of((root_ / "file" / "t.toml").string());
    ADD_FAILURE() << "a file as the folder";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exists and is not a folder"));
  }
  EXPECT_NO_THROW(out.make_folder_of("t.toml"));  // the working folder
}

TEST_F(AtomicOutput, CheckOutputPathsRefusesWhatCannotBeWrittenNamingIt) {
  const fs::path in = root_ / "log.csv", dir = root_ / "dir";
  put(in, "t,pe,pn\n");
  fs::create_directories(dir);
  const auto problem = [&](const std::vector<fs::path>& files) -> std::string {
    try {
      check_output_paths(files, {in});
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(problem({root_ / "a.toml", root_ / "b.csv"}), "");
  EXPECT_EQ(problem({root_ / "a.toml", root_ / "." / "a.toml"}),
            (root_ / "." / "a.toml").string() + ": given for two outputs");
  EXPECT_EQ(problem({dir / ""}), (dir / "").string() + ": expected a file path");
  EXPECT_EQ(problem({dir}), dir.string() + ": is a folder; expected a file path");
  EXPECT_EQ(problem({root_ / "x" / ".." / "log.csv"}), (root_ / "x" / ".." / "log.csv").string() +
                                                           ": output would replace the input " +
                                                           in.string());
  EXPECT_EQ(names_in(root_), (Names{"dir", "log.csv"}));
}

TEST_F(AtomicOutput, StagingAFileTwiceIsRefused) {
  OutputSet out(root_ / "run");
  out.stage("a.csv", "1");
  EXPECT_THROW(out.append("a.csv", "2"), OutputError);
}

ino_t inode_of(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

std::string this_host() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}

// The id of a process that has ended (waited for), as a killed run's.
pid_t a_dead_process() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// An existing folder of files is replaced by one rename (a new folder in
// its place): the files the set does not write stay, as the same files.
TEST_F(AtomicOutput, AnExistingFolderOfFilesIsSwappedWholeKeepingTheOthers) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir);
  put(dir / "track.csv", "old track");
  put(dir / "notes.txt", "the user's");
  fs::create_symlink("notes.txt", dir / "link.txt");
  ::chmod(dir.c_str(), 0750);
  const ino_t folder_before = inode_of(dir), notes_before = inode_of(dir / "notes.txt");
  {
    OutputSet out(dir);
    out.stage("track.csv", "new track");
    out.stage("summary.json", "{}");
    EXPECT_EQ(get(dir / "track.csv"), "old track");
    out.commit();
  }
  EXPECT_NE(inode_of(dir), folder_before);  // swapped in, not filled file by file
  EXPECT_EQ(get(dir / "track.csv"), "new track");
  EXPECT_EQ(get(dir / "summary.json"), "{}");
  EXPECT_EQ(inode_of(dir / "notes.txt"), notes_before);
  EXPECT_EQ(get(dir / "notes.txt"), "the user's");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(get(dir / "link.txt"), "the user's");
  struct stat st {};
  ASSERT_EQ(::stat(dir.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0750u);  // the folder's permissions stay
  EXPECT_EQ(names_in(dir), (Names{"link.txt", "notes.txt", "summary.json", "track.csv"}));
  EXPECT_EQ(names_in(root_), (Names{"run"}));  // nothing staged or old left beside it
}

// A folder inside cannot be carried across by a link: the files go in one
// by one, into the same folder, and leave no journal.
TEST_F(AtomicOutput, AFolderHoldingAFolderIsFilledFileByFile) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir / "report");
  put(dir / "report" / "report.html", "kept");
  put(dir / "track.csv", "old track");
  const ino_t folder_before = inode_of(dir);
  {
    OutputSet out(dir);
    out.stage("track.csv", "new track");
    out.stage("summary.json", "{}");
    out.commit();
  }
  EXPECT_EQ(inode_of(dir), folder_before);
  EXPECT_EQ(get(dir / "track.csv"), "new track");
  EXPECT_EQ(get(dir / "report" / "report.html"), "kept");
  EXPECT_EQ(names_in(dir), (Names{"report", "summary.json", "track.csv"}));
  EXPECT_EQ(names_in(root_), (Names{"run"}));
}

// What a killed run left (its staged folder beside the output, temporaries
// and backups in it) goes with the next set on that folder; a live
// process's temporaries stay.
TEST_F(AtomicOutput, TemporariesOfAKilledRunGoWithTheNextSet) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir);
  put(dir / "track.csv", "old track");
  const std::string dead = "-" + this_host() + "-" + std::to_string(a_dead_process());
  const std::string live = "-" + this_host() + "-1";  // init never ends
  fs::create_directories(root_ / (".run.tmp" + dead + "-7"));
  put(root_ / (".run.tmp" + dead + "-7") / "track.csv", "half");
  put(dir / (".track.csv.tmp" + dead + "-8"), "half");
  put(dir / (".track.csv.old" + dead + "-9"), "old");
  put(dir / (".overlay.avi.tmp" + dead + "-10.avi"), "half");
  put(dir / (".track.csv.tmp" + live + "-11"), "being written");
  put(dir / (".track.csv.tmp-otherhost" + dead.substr(this_host().size() + 1) + "-12"), "theirs");
  {
    OutputSet out(dir);
    out.stage("track.csv", "new track");
    out.commit();
  }
  EXPECT_EQ(get(dir / "track.csv"), "new track");
  EXPECT_EQ(names_in(root_), (Names{"run"}));
  Names left{".track.csv.tmp" + live + "-11",
             ".track.csv.tmp-otherhost" + dead.substr(this_host().size() + 1) + "-12", "track.csv"};
  std::sort(left.begin(), left.end());
  EXPECT_EQ(names_in(dir), left);
}

// A run killed between two renames of a file-by-file commit leaves its
// journal; the next set on the folder completes that commit before its own
// work, also when it then fails.
TEST_F(AtomicOutput, AnInterruptedCommitIsCompletedByTheNextSet) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir / "report");
  const std::string dead = "-" + this_host() + "-" + std::to_string(a_dead_process());
  // Written as the killed run left it: a.csv already new, b.csv still old,
  // its new content in the staged folder; c.csv moved aside, not yet back.
  const fs::path staged = root_ / (".run.tmp" + dead + "-1");
  fs::create_directories(staged);
  put(dir / "a.csv", "new a");
  put(dir / "b.csv", "old b");
  put(staged / "b.csv", "new b");
  put(staged / "c.csv", "new c");
  put(dir / (".c.csv.old" + dead + "-4"), "old c");
  const auto line = [](const std::vector<fs::path>& f) {
    std::string s = "move";
    for (const fs::path& p : f)
      s.append("\t").append(p.string());
    return s + "\n";
  };
  const fs::path journal = dir / (".tsp-commit" + dead + "-9");
  put(journal, "journal\t" + journal.string() + "\n" +
                   line({staged / "a.csv", dir / "a.csv", dir / (".a.csv.old" + dead + "-2")}) +
                   line({staged / "b.csv", dir / "b.csv", dir / (".b.csv.old" + dead + "-3")}) +
                   line({staged / "c.csv", dir / "c.csv", dir / (".c.csv.old" + dead + "-4")}) +
                   "end\n");
  try {
    OutputSet out(dir);
    out.stage("a.csv", "this run's");
    throw std::runtime_error("this run fails");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(get(dir / "a.csv"), "new a");
  EXPECT_EQ(get(dir / "b.csv"), "new b");
  EXPECT_EQ(get(dir / "c.csv"), "new c");
  EXPECT_EQ(names_in(dir), (Names{"a.csv", "b.csv", "c.csv", "report"}));
  EXPECT_EQ(names_in(root_), (Names{"run"}));
}

// tsp-tune killed between renaming its config and its table leaves both
// folders' journals; a reader of either file completes the commit before it
// reads, so it sees the new config, never the old one beside a new table.
TEST_F(AtomicOutput, AReaderCompletesAnInterruptedCommitFirst) {
  const fs::path tuned = root_ / "tuned", tables = root_ / "tables";
  fs::create_directories(tuned);
  fs::create_directories(tables);
  const std::string dead = "-" + this_host() + "-" + std::to_string(a_dead_process());
  // The table is in place; the config is still the old one, its new
  // content staged beside it.
  const fs::path config_temp = tuned / (".tuned.toml.tmp" + dead + "-1");
  put(tuned / "tuned.toml", "old config");
  put(config_temp, "new config");
  put(tables / "tuning.csv", "new table");
  const fs::path j1 = tuned / (".tsp-commit" + dead + "-3"),
                 j2 = tables / (".tsp-commit" + dead + "-3");
  const std::string journal = "journal\t" + j1.string() + "\njournal\t" + j2.string() + "\n" +
                              "move\t" + (tables / (".tuning.csv.tmp" + dead + "-2")).string() +
                              "\t" + (tables / "tuning.csv").string() + "\t" +
                              (tables / (".tuning.csv.old" + dead + "-4")).string() + "\n" +
                              "move\t" + config_temp.string() + "\t" +
                              (tuned / "tuned.toml").string() + "\t" +
                              (tuned / (".tuned.toml.old" + dead + "-5")).string() + "\nend\n";
  put(j1, journal);
  put(j2, journal);
  EXPECT_EQ(tsp::read_file(tuned / "tuned.toml"), "new config");
  EXPECT_EQ(names_in(tuned), (Names{"tuned.toml"}));
  EXPECT_EQ(names_in(tables), (Names{"tuning.csv"}));
  // A folder is looked at once a process: a second read finds nothing to do.
  EXPECT_FALSE(tsp::complete_interrupted_commits(tuned / "tuned.toml"));
}

// A journal cut short (killed while writing it) was never acted on: the old
// files stay, the new ones go.
TEST_F(AtomicOutput, AJournalCutShortLeavesTheOldFiles) {
  const fs::path dir = root_ / "run";
  fs::create_directories(dir / "report");
  const std::string dead = "-" + this_host() + "-" + std::to_string(a_dead_process());
  put(dir / "a.csv", "old a");
  put(dir / (".a.csv.tmp" + dead + "-1"), "new a");
  put(dir / (".tsp-commit" + dead + "-2"),
      "move\t" + (dir / (".a.csv.tmp" + dead + "-1")).string() + "\t" + (dir / "a.csv").string() +
          "\t" + (dir / (".a.csv.old" + dead + "-3")).string() + "\n");  // no "end"
  { OutputSet out(dir); }
  EXPECT_EQ(get(dir / "a.csv"), "old a");
  EXPECT_EQ(names_in(dir), (Names{"a.csv", "report"}));
}

// Files named by their own paths are renamed in one by one: the journal is
// written in each of their folders and gone after the commit.
TEST_F(AtomicOutput, FilesInSeveralFoldersLeaveNoJournal) {
  fs::create_directories(root_ / "a");
  fs::create_directories(root_ / "b");
  put(root_ / "a" / "x.toml", "old");
  {
    OutputSet out = OutputSet::in_existing_folders();
    out.stage((root_ / "a" / "x.toml").string(), "new x");
    out.stage((root_ / "b" / "y.csv").string(), "new y");
    out.commit();
  }
  EXPECT_EQ(get(root_ / "a" / "x.toml"), "new x");
  EXPECT_EQ(names_in(root_ / "a"), (Names{"x.toml"}));
  EXPECT_EQ(names_in(root_ / "b"), (Names{"y.csv"}));
}

}  // namespace
}  // namespace tsp
