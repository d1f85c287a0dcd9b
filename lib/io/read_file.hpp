#pragma once
// Reading an input file whole, with the one error every reader gives for a
// file that is not there or not a file.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace tsp {

/// The whole content of `path`; throws InputError naming it when it is
/// missing, a folder, or cannot be read.
std::string read_file(const std::filesystem::path& path);

/// The whole content of `path` mapped into memory, read-only, for the large
/// inputs (a 1 M row log is 44 MB: a copy of it into a string was a tenth
/// of a run, most of it zeroing and faulting in the copy's pages). Where a
/// file cannot be mapped (a pipe, a special file) it is read as read_file()
/// does; the errors are read_file()'s.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view text() const { return text_; }

 private:
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string copy_;  // when not mapped
  std::string_view text_;
};

}  // namespace tsp
