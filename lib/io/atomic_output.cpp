#include "io/atomic_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tsp {

namespace {

std::string temp_suffix() {
  static std::mt19937_64 rng{std::random_device{}()};
  return ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rng() % 1000000000ULL);
}

// Writes and flushes `content` to `path`; false with errno-derived reason.
bool write_all(const fs::path& path, std::string_view content, std::string& why) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    why = std::strerror(errno);
    return false;
  }
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !flushed || !closed) {
    why = std::strerror(wrote ? errno : write_errno);
    return false;
  }
  return true;
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

OutputSet::OutputSet(fs::path dir, std::vector<fs::path> inputs)
    : dir_(std::move(dir)), inputs_(std::move(inputs)) {
  std::error_code ec;
  if (dir_.empty()) throw OutputError("output folder: an empty path was given");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) {
    for (const auto& in : inputs_)
      if (same_file(in, dir_))
        throw OutputError(dir_.string() +
                          ": the output folder is the input file; give -o a folder");
    throw OutputError(dir_.string() + ": exists and is not a folder; expected an output folder");
  }
  if (!fs::exists(dir_, ec)) {
    // Note every level that is missing, so that discard() removes them all.
    for (fs::path p = dir_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      created_dirs_.push_back(p);
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir_, ec);
    if (ec) {
      discard();  // a partial create leaves some levels behind
      throw OutputError(dir_.string() + ": cannot create output folder: " + ec.message());
    }
  }
  if (::access(dir_.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    discard();  // the destructor does not run for a constructor that throws
    throw OutputError(dir_.string() + ": output folder is not writable: " + why);
  }
}

OutputSet::~OutputSet() {
  if (!committed_) discard();
}

void OutputSet::discard() noexcept {
  std::error_code ec;
  for (auto& s : staged_) {
    if (s.file) std::fclose(s.file);
    fs::remove(s.temp, ec);
  }
  staged_.clear();
  for (const auto& d : created_dirs_)
    fs::remove(d, ec);  // only succeeds if still empty
  created_dirs_.clear();
}

OutputSet::Staged& OutputSet::open(const std::string& name) {
  for (Staged& s : staged_)
    if (s.name == name) {
      if (!s.file) throw OutputError(s.final.string() + ": written twice");
      return s;
    }
  Staged s{name, dir_ / (name + temp_suffix()), dir_ / name, nullptr};
  for (const auto& in : inputs_)
    if (same_file(in, s.final))
      throw OutputError(s.final.string() + ": output would replace the input " + in.string() +
                        "; choose another output folder");
  s.file = std::fopen(s.temp.c_str(), "wb");
  if (!s.file) throw OutputError(s.final.string() + ": cannot write: " + std::strerror(errno));
  staged_.push_back(std::move(s));
  return staged_.back();
}

void OutputSet::close(Staged& s) {
  if (!s.file) return;
  const bool flushed = std::fflush(s.file) == 0;
  const int why = errno;
  const bool closed = std::fclose(s.file) == 0;
  s.file = nullptr;
  if (!flushed || !closed)
    throw OutputError(s.final.string() + ": cannot write: " + std::strerror(flushed ? errno : why));
}

void OutputSet::append(const std::string& name, std::string_view chunk) {
  Staged& s = open(name);
  if (std::fwrite(chunk.data(), 1, chunk.size(), s.file) != chunk.size())
    throw OutputError(s.final.string() + ": cannot write: " + std::strerror(errno));
}

void OutputSet::stage(const std::string& name, std::string_view content) {
  append(name, content);
  close(open(name));
}

void OutputSet::commit() {
  for (Staged& s : staged_)
    close(s);
  for (const auto& s : staged_) {
    std::error_code ec;
    fs::rename(s.temp, s.final, ec);
    if (ec) throw OutputError(s.final.string() + ": cannot move into place: " + ec.message());
  }
  staged_.clear();
  committed_ = true;
}

void write_file_atomically(const fs::path& path, std::string_view content,
                           const std::vector<fs::path>& inputs) {
  for (const auto& in : inputs)
    if (same_file(in, path))
      throw OutputError(path.string() + ": output would replace the input; choose another path");
  fs::path parent = path.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw OutputError(path.string() + ": folder " + parent.string() + " does not exist");
  if (fs::is_directory(path, ec))
    throw OutputError(path.string() + ": is a folder; expected a file path");
  const fs::path temp = path.string() + temp_suffix();
  std::string why;
  if (!write_all(temp, content, why)) {
    fs::remove(temp, ec);
    throw OutputError(path.string() + ": cannot write: " + why);
  }
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw OutputError(path.string() + ": cannot move into place: " + ec.message());
  }
}

std::string read_file(const fs::path& path) {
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

}  // namespace tsp
