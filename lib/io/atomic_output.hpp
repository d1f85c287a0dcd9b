#pragma once
// Outputs are written whole or not at all, also when the process is killed:
// a folder of outputs is staged beside the folder and swapped in by one
// rename; files named by their own paths are renamed in one by one under a
// journal that the next run into their folder completes. Inputs are never
// written to.

#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tsp {

/// A set of output files that appear together or not at all.
///
///   OutputSet out("run1", {log_path});
///   out.stage("track.csv", track_text);     // written to a temporary
///   out.stage("summary.json", summary);
///   out.commit();                            // all in place at once
///
/// If commit() is never reached (an exception, an early return) the
/// destructor removes the temporaries, and the folders it made too.
///
/// A file that another library writes itself (cv::VideoWriter) is reserved:
///
///   cv::VideoWriter video(out.reserve("overlay.avi").string(), ...);
///   ...
///   video.release();                         // before commit
///   out.commit();
///
/// A set made on a folder stages its files in a hidden folder beside it
/// (".NAME.tmp-HOST-PID-N/"), and commit() moves that folder into place by
/// one rename: when the folder is missing, a rename; when it exists and
/// holds only files, the old files the set does not replace are hard-linked
/// into the staged folder and the two are exchanged (renameat2
/// RENAME_EXCHANGE). A process killed at any instant leaves the folder as it
/// was or as the set made it, never a mix. Where that cannot be done (the
/// folder holds folders, is a mount point or the working folder, or its
/// parent is not writable; a file system without RENAME_EXCHANGE) the files
/// are renamed in one by one under a journal (".tsp-commit-HOST-PID-N" in
/// their folder); a kill during those renames leaves a mix until the next
/// set made on that folder completes the journal. Every set also removes
/// the temporaries that killed processes of this host left in its folder
/// and beside it.
class OutputSet {
 public:
  /// `dir` is created if missing. Throws OutputError when it cannot be
  /// created or written, or is an existing file.
  /// `inputs` are files that no output may replace.
  OutputSet(std::filesystem::path dir, std::vector<std::filesystem::path> inputs = {});
  /// A set whose names are paths of their own (a/x.csv, /tmp/y.avi), for a
  /// tool whose outputs need not share a folder. Their folders must exist.
  static OutputSet in_existing_folders(std::vector<std::filesystem::path> inputs = {});
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Makes the folder of output `name` when it is missing (every level),
  /// for a set from in_existing_folders whose tool creates its outputs'
  /// folders; they are removed again, if still empty, unless the set is
  /// committed. Throws OutputError when the folder is a file, cannot be
  /// made or is not writable.
  void make_folder_of(const std::string& name);
  /// The final path of output `name` inside the folder.
  std::filesystem::path path_of(const std::string& name) const { return dir_ / name; }
  /// Writes `content` to a temporary beside `name`; throws OutputError.
  void stage(const std::string& name, std::string_view content);
  /// Appends `chunk` to the temporary of `name` (opened at the first chunk),
  /// for outputs too large to hold in memory whole; throws OutputError.
  void append(const std::string& name, std::string_view chunk);
  /// A temporary path for output `name` that the caller writes itself. It
  /// ends with `name`'s extension (writers pick the format from it). Throws
  /// OutputError for a name that would replace an input or is already taken.
  std::filesystem::path reserve(const std::string& name);
  /// Puts every staged and reserved file in place, all or none: by one
  /// rename of the staged folder where it can (see above), else file by file
  /// under a journal, the files they replace moved aside first and put back
  /// if any rename fails. Throws OutputError naming the file, also for a
  /// reserved file that was never written.
  void commit();

 private:
  struct Staged {
    std::string name;
    std::filesystem::path temp, final;
    std::FILE* file = nullptr;     ///< open while chunks may still come
    bool reserved = false;         ///< written by the caller, not through this set
    std::filesystem::path aside;   ///< where the replaced file goes, during commit()
    std::filesystem::path backup;  ///< the replaced file, once moved aside
    bool installed = false;        ///< renamed into place, during commit()
  };
  struct AnyFolder {};
  OutputSet(AnyFolder, std::vector<std::filesystem::path> inputs) : inputs_(std::move(inputs)) {}
  void make_folder(const std::filesystem::path& dir, std::filesystem::path named = {});
  void set_up_staging();
  void tidy_folder(const std::filesystem::path& dir);
  Staged& open(const std::string& name);
  Staged& add(const std::string& name, bool reserved);
  static void close(Staged& s);
  bool swap_folder_in();
  void commit_file_by_file();
  void install_all();
  std::string undo();
  void discard() noexcept;
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<Staged> staged_;
  std::vector<std::filesystem::path> created_dirs_;  ///< folders it made
  std::vector<std::filesystem::path> tidied_;        ///< folders cleared of stale temporaries
  /// The hidden folder the files of a folder set are written to; empty for
  /// a set from in_existing_folders.
  std::filesystem::path staging_;
  bool staging_beside_ = false;  ///< staging_ is beside dir_ (so it can be swapped in)
  bool committed_ = false;
};

/// Writes one file whole or not at all (temporary + rename). Throws
/// OutputError, naming the file, when it cannot; refuses to replace any of
/// `inputs`.
void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           const std::vector<std::filesystem::path>& inputs = {});

/// Refuses, before any work, output paths that cannot all be written: the
/// same file given for two outputs, a path without a file name or naming a
/// folder, a file that is one of `inputs`. Throws OutputError naming it.
void check_output_paths(const std::vector<std::filesystem::path>& files,
                        const std::vector<std::filesystem::path>& inputs);

/// Completes the commits that killed tsp processes of this host left under
/// a journal in the folder of `input` (in `input` itself, a folder), so that
/// no reader sees half of one: tsp-tune's config and table, tsp-simulate's
/// files. Each folder is looked at once a process; true when a commit was
/// completed. Every reader of a file calls it (read_file, MappedFile, the
/// --config reader).
bool complete_interrupted_commits(const std::filesystem::path& input);

/// True when a and b name the same file (existing or not).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace tsp
