#include "io/atomic_output.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <thread>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tsp {

namespace {

// "-PID-N", N random: unique among processes and among the threads of one.
std::string unique_suffix() {
  // One engine per thread (an engine is not safe to share); the thread id in
  // the seed keeps threads apart even if random_device repeats itself.
  thread_local std::mt19937_64 rng{std::random_device{}() ^
                                   std::hash<std::thread::id>{}(std::this_thread::get_id())};
  // Appends, not `"literal" + std::string`: g++ 12 warns falsely (-Wrestrict) on those.
  std::string s = "-";
  s.append(std::to_string(::getpid())).append("-").append(std::to_string(rng() % 1000000000ULL));
  return s;
}

// A hidden name beside `final`: ".NAME" + tag + unique_suffix() + ext.
fs::path hidden_beside(const fs::path& final, const std::string& tag, const std::string& ext = "") {
  std::string name = ".";
  name.append(final.filename().string()).append(tag).append(unique_suffix()).append(ext);
  return final.parent_path() / name;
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
  // Absolute first: weakly_canonical resolves only the part that exists, so
  // a missing "x.csv" and "./x.csv" would differ.
  return fs::weakly_canonical(fs::absolute(a, ec), ec) ==
         fs::weakly_canonical(fs::absolute(b, ec), ec);
}

OutputSet::OutputSet(fs::path dir, std::vector<fs::path> inputs)
    : dir_(std::move(dir)), inputs_(std::move(inputs)) {
  if (dir_.empty()) throw OutputError("output folder: an empty path was given");
  make_folder(dir_);
}

void OutputSet::make_folder_of(const std::string& name) {
  const fs::path folder = path_of(name).parent_path();
  make_folder(folder.empty() ? fs::path(".") : folder);
}

void OutputSet::make_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    for (const auto& in : inputs_)
      if (same_file(in, dir))
        throw OutputError(dir.string() + ": the output folder is the input file; give -o a folder");
    throw OutputError(dir.string() + ": exists and is not a folder; expected an output folder");
  }
  // Every level that is missing, deepest first, so that all of them go if
  // this fails or the set is discarded.
  std::vector<fs::path> made;
  const auto undo = [&made] {
    std::error_code ignored;
    for (const auto& d : made)
      fs::remove(d, ignored);  // only succeeds if still empty
  };
  if (!fs::exists(dir, ec)) {
    for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      made.push_back(p);
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) {
      undo();  // a partial create leaves some levels behind
      throw OutputError(dir.string() + ": cannot create output folder: " + ec.message());
    }
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    undo();
    throw OutputError(dir.string() + ": output folder is not writable: " + why);
  }
  created_dirs_.insert(created_dirs_.end(), made.begin(), made.end());
}

OutputSet OutputSet::in_existing_folders(std::vector<fs::path> inputs) {
  return OutputSet(AnyFolder{}, std::move(inputs));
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
  // Deepest first also across folders made one after the other (a/ then a/b/).
  std::sort(created_dirs_.begin(), created_dirs_.end(), std::greater<>());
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
  return add(name, /*reserved=*/false);
}

OutputSet::Staged& OutputSet::add(const std::string& name, bool reserved) {
  Staged s;
  s.name = name;
  s.final = path_of(name);
  s.reserved = reserved;
  for (const Staged& other : staged_)
    if (other.name == name || same_file(other.final, s.final))
      throw OutputError(s.final.string() + ": written twice (also as " + other.final.string() +
                        ")");
  for (const auto& in : inputs_)
    if (same_file(in, s.final))
      throw OutputError(s.final.string() + ": output would replace the input " + in.string() +
                        "; choose another output folder");
  // A reserved file's writer picks the format from the extension: keep it last.
  s.temp = hidden_beside(s.final, ".tmp", reserved ? s.final.extension().string() : "");
  if (!reserved) {
    s.file = std::fopen(s.temp.c_str(), "wb");
    if (!s.file) throw OutputError(s.final.string() + ": cannot write: " + std::strerror(errno));
  }
  staged_.push_back(std::move(s));
  return staged_.back();
}

fs::path OutputSet::reserve(const std::string& name) {
  // Nothing is opened here, so a missing folder would show only as the
  // writer's failure, naming the temporary.
  const fs::path folder = path_of(name).parent_path();
  std::error_code ec;
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw OutputError(path_of(name).string() + ": folder " + folder.string() + " does not exist");
  return add(name, /*reserved=*/true).temp;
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
  for (const Staged& s : staged_) {
    std::error_code ec;
    if (s.reserved && !fs::is_regular_file(s.temp, ec))
      throw OutputError(s.final.string() + ": was never written (its writer made no file)");
  }
  install_all();
  std::error_code ec;
  for (const Staged& s : staged_)
    if (!s.backup.empty()) fs::remove(s.backup, ec);
  staged_.clear();
  committed_ = true;
}

// Every file to be replaced moves aside first, then the new ones move in, so
// that a rename failing at any step can put the old set back whole.
void OutputSet::install_all() {
  const auto fail = [this](const Staged& s, const std::string& step, const std::error_code& ec) {
    const std::string left = undo();
    throw OutputError(s.final.string() + ": " + step + ": " + ec.message() + left);
  };
  for (Staged& s : staged_) {
    std::error_code ec;
    const fs::file_status old = fs::symlink_status(s.final, ec);
    // A folder is not an old output: it stays, and the rename onto it fails.
    if (!fs::exists(old) || fs::is_directory(old)) continue;
    const fs::path backup = hidden_beside(s.final, ".old");
    fs::rename(s.final, backup, ec);
    if (ec) fail(s, "cannot move the old file aside", ec);
    s.backup = backup;
  }
  for (Staged& s : staged_) {
    std::error_code ec;
    fs::rename(s.temp, s.final, ec);
    if (ec) fail(s, "cannot move into place", ec);
    s.installed = true;
  }
}

// Removes the files already moved into place and puts the old ones back.
// Returns what could not be put back (then the old file keeps its backup
// name, so that it is not lost), for the error message.
std::string OutputSet::undo() {
  std::string left;
  for (auto s = staged_.rbegin(); s != staged_.rend(); ++s) {
    std::error_code ec;
    if (s->installed) fs::remove(s->final, ec);
    s->installed = false;
    if (s->backup.empty()) continue;
    fs::rename(s->backup, s->final, ec);
    if (ec) left += "; the old file is left at " + s->backup.string();
    s->backup.clear();
  }
  return left;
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
  const fs::path temp = hidden_beside(path, ".tmp");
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

void check_output_paths(const std::vector<fs::path>& files, const std::vector<fs::path>& inputs) {
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(files[i], files[j]))
        throw OutputError(files[i].string() + ": given for two outputs");
  for (const fs::path& f : files) {
    if (f.filename().empty()) throw OutputError(f.string() + ": expected a file path");
    for (const fs::path& in : inputs)
      if (same_file(f, in))
        throw OutputError(f.string() + ": output would replace the input " + in.string());
    std::error_code ec;
    if (fs::is_directory(f, ec))
      throw OutputError(f.string() + ": is a folder; expected a file path");
  }
}

}  // namespace tsp
