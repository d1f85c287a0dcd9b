#include "io/read_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.hpp"
#include "io/atomic_output.hpp"

namespace fs = std::filesystem;

namespace tsp {

std::string read_file(const fs::path& path) {
  complete_interrupted_commits(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), 0, 0, "no such file");
  if (fs::is_directory(path, ec))
    throw InputError(path.string(), 0, 0, "is a folder; expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path.string(), 0, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(text.data(), size);
  }
  if (!in && !in.eof()) throw InputError(path.string(), 0, 0, "read failed");
  return text;
}

MappedFile::MappedFile(const fs::path& path) {
  complete_interrupted_commits(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    if (fd >= 0) ::close(fd);
    copy_ = read_file(path);  // it says what is wrong (or reads it after all)
    text_ = copy_;
    return;
  }
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    size_ = static_cast<std::size_t>(st.st_size);
    // Populated up front: one pass through the page cache, not a fault a page.
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (m != MAP_FAILED) {
      map_ = m;
      ::madvise(map_, size_, MADV_SEQUENTIAL);
      text_ = std::string_view(static_cast<const char*>(map_), size_);
      ::close(fd);
      return;
    }
  }
  // A pipe (`<(zcat log.gz)`), a device, or a map refused: read from this
  // very descriptor (a pipe opened twice would wait for a second writer).
  char buf[1 << 16];
  for (;;) {
    const ::ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      copy_.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      const int err = errno;
      ::close(fd);
      throw InputError(path.string(), 0, 0, std::string("read failed: ") + std::strerror(err));
    }
  }
  ::close(fd);
  text_ = copy_;
}

MappedFile::~MappedFile() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace tsp
