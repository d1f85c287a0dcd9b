#pragma once
// Outputs are written whole or not at all: each file goes to a temporary in
// its destination folder and is renamed into place only when every file of
// the set has been written; a rename that fails puts the old files back.
// Inputs are never written to.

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
///   out.commit();                            // all renamed into place
///
/// If commit() is never reached (an exception, an early return) the
/// destructor removes the temporaries, and the folder too if it created it.
///
/// A file that another library writes itself (cv::VideoWriter) is reserved:
///
///   cv::VideoWriter video(out.reserve("overlay.avi").string(), ...);
///   ...
///   video.release();                         // before commit
///   out.commit();
///
/// Temporaries and the backups of replaced files are hidden (".name...") and
/// live beside their final file, so that each rename stays in one file system.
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
  /// Renames every staged and reserved file into place, all or none: files
  /// they replace are moved aside first and put back if any rename fails.
  /// Throws OutputError naming the file, also for a reserved file that was
  /// never written.
  void commit();

 private:
  struct Staged {
    std::string name;
    std::filesystem::path temp, final;
    std::FILE* file = nullptr;     ///< open while chunks may still come
    bool reserved = false;         ///< written by the caller, not through this set
    std::filesystem::path backup;  ///< the replaced file, during commit()
    bool installed = false;        ///< renamed into place, during commit()
  };
  struct AnyFolder {};
  OutputSet(AnyFolder, std::vector<std::filesystem::path> inputs) : inputs_(std::move(inputs)) {}
  void make_folder(const std::filesystem::path& dir);
  Staged& open(const std::string& name);
  Staged& add(const std::string& name, bool reserved);
  static void close(Staged& s);
  void install_all();
  std::string undo();
  void discard() noexcept;
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<Staged> staged_;
  std::vector<std::filesystem::path> created_dirs_;  ///< folders it made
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

/// True when a and b name the same file (existing or not).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace tsp
