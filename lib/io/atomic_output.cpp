#include "io/atomic_output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace tsp {

namespace {

// This host's name, in every temporary's name: a process id says whether
// the temporary's writer is gone only on the host that ran it (a shared
// folder may be written from several).
const std::string& host_name() {
  static const std::string name = [] {
    char h[256] = {};
    if (::gethostname(h, sizeof h - 1) != 0 || !h[0]) return std::string("host");
    std::string s = h;
    for (char& c : s)
      if (c == '/' || c == '\t' || c == '\n') c = '_';
    return s;
  }();
  return name;
}

// "-HOST-PID-N", N random: unique among hosts, processes and the threads of one.
std::string unique_suffix() {
  // One engine per thread (an engine is not safe to share); the thread id in
  // the seed keeps threads apart even if random_device repeats itself.
  thread_local std::mt19937_64 rng{std::random_device{}() ^
                                   std::hash<std::thread::id>{}(std::this_thread::get_id())};
  // Appends, not `"literal" + std::string`: g++ 12 warns falsely (-Wrestrict) on those.
  std::string s = "-";
  s.append(host_name()).append("-").append(std::to_string(::getpid())).append("-");
  s.append(std::to_string(rng() % 1000000000ULL));
  return s;
}

// A hidden name beside `final`: ".NAME" + tag + unique_suffix() + ext.
fs::path hidden_beside(const fs::path& final, const std::string& tag, const std::string& ext = "") {
  std::string name = ".";
  name.append(final.filename().string()).append(tag).append(unique_suffix()).append(ext);
  return final.parent_path() / name;
}

constexpr const char* kJournal = ".tsp-commit";

// True for a hidden name made by unique_suffix() on this host by a process
// that is gone: what a killed run left behind.
bool left_by_a_dead_process(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return false;
  const std::string mark = "-" + host_name() + "-";
  const std::size_t at = name.rfind(mark);
  if (at == std::string::npos) return false;
  const char* p = name.c_str() + at + mark.size();
  char* end = nullptr;
  const long pid = std::strtol(p, &end, 10);
  if (end == p || *end != '-' || pid <= 0) return false;
  if (!std::isdigit(static_cast<unsigned char>(end[1]))) return false;
  const std::string before = name.substr(0, at);
  const auto ends_with = [&](const std::string& tag) {
    return before.size() > tag.size() &&
           before.compare(before.size() - tag.size(), tag.size(), tag) == 0;
  };
  if (before != kJournal && !ends_with(".tmp") && !ends_with(".old")) return false;
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// A test may ask every commit to wait at its steps, so that a kill can be
// timed to land inside one (TSP_TEST_PAUSE_IN_COMMIT=SECONDS).
void pause_for_tests() {
  static const double seconds = [] {
    const char* v = std::getenv("TSP_TEST_PAUSE_IN_COMMIT");
    return v ? std::atof(v) : 0.0;
  }();
  if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

// A path on one line of a journal: backslash, tab and line break escaped.
std::string escaped(const fs::path& p) {
  std::string s;
  for (char c : p.string()) {
    if (c == '\\')
      s += "\\\\";
    else if (c == '\t')
      s += "\\t";
    else if (c == '\n')
      s += "\\n";
    else
      s += c;
  }
  return s;
}

std::vector<std::string> journal_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\t') {
      fields.emplace_back();
    } else if (c == '\\' && i + 1 < line.size()) {
      const char e = line[++i];
      fields.back() += e == 't' ? '\t' : e == 'n' ? '\n' : e;
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

bool exists_here(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

// Completes the commit a killed process began: every new file was whole
// before its journal was written, so the commit is rolled forward.
void complete_journal(const fs::path& journal) {
  std::string text;
  {
    std::FILE* f = std::fopen(journal.c_str(), "rb");
    if (!f) return;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;)
      text.append(buf, n);
    std::fclose(f);
  }
  std::vector<std::vector<std::string>> moves;
  std::vector<fs::path> copies;
  std::size_t start = 0;
  bool whole = false;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) break;  // a journal cut short was never acted on
    const std::vector<std::string> f = journal_fields(text.substr(start, end - start));
    start = end + 1;
    if (f.size() == 4 && f[0] == "move") moves.push_back(f);
    if (f.size() == 2 && f[0] == "journal") copies.emplace_back(f[1]);
    if (f.size() == 1 && f[0] == "end") whole = true;
  }
  std::error_code ec;
  if (whole)
    for (const auto& m : moves) {
      const fs::path temp = m[1], final = m[2], backup = m[3];
      if (!exists_here(temp)) continue;  // moved in before the kill
      if (exists_here(final) && !exists_here(backup)) fs::rename(final, backup, ec);
      fs::rename(temp, final, ec);
      if (ec && !exists_here(final) && exists_here(backup)) fs::rename(backup, final, ec);
    }
  for (const auto& m : moves) {
    if (whole && !exists_here(m[2])) continue;  // keep the old file rather than nothing
    fs::remove(m[3], ec);
    fs::remove(m[1], ec);
  }
  for (const fs::path& c : copies)
    if (c != journal) fs::remove(c, ec);
  fs::remove(journal, ec);
}

// The folder itself, however it was spelled ("out/", "./out"): absolute,
// without a trailing separator.
fs::path folder_itself(const fs::path& dir) {
  std::error_code ec;
  fs::path full = fs::absolute(dir, ec).lexically_normal();
  if (full.filename().empty()) full = full.parent_path();
  return full;
}

// A folder swapped away under the working folder would leave this process,
// and the shell that started it, in a removed folder.
bool is_working_folder_or_above(const fs::path& dir) {
  std::error_code ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path d = fs::weakly_canonical(folder_itself(dir), ec);
  if (d.empty() || cwd.empty()) return true;  // unknown: do not swap
  auto c = cwd.begin();
  for (auto i = d.begin(); i != d.end(); ++i, ++c)
    if (!i->empty() && (c == cwd.end() || *i != *c)) return false;
  return true;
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
  set_up_staging();
}

// The staged folder goes beside the output folder when it can be swapped in
// from there (same file system, a writable parent, not the working folder);
// else inside it, and the files move in one by one.
void OutputSet::set_up_staging() {
  std::error_code ec;
  const fs::file_status st = fs::status(dir_, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    for (const auto& in : inputs_)
      if (same_file(in, dir_))
        throw OutputError(dir_.string() +
                          ": the output folder is the input file; give -o a folder");
    throw OutputError(dir_.string() + ": exists and is not a folder; expected an output folder");
  }
  const fs::path full = folder_itself(dir_);
  const fs::path parent = full.parent_path();
  const std::string name = full.filename().string();
  bool beside = !name.empty() && name != "." && name != ".." && parent != full;
  if (beside) {
    if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
      throw OutputError(dir_.string() + ": cannot create output folder: " + std::strerror(ENOTDIR));
    // The levels above, removed again without a commit; errors name the
    // folder asked for.
    if (!fs::exists(parent, ec)) make_folder(parent, dir_);
    struct stat d {
    }, p{};
    if (::access(parent.c_str(), W_OK | X_OK) != 0) beside = false;
    if (::lstat(full.c_str(), &d) == 0) {
      if (::access(full.c_str(), W_OK | X_OK) != 0)
        throw OutputError(dir_.string() +
                          ": output folder is not writable: " + std::strerror(errno));
      // A link to a folder stays a link; a mount point cannot be renamed.
      if (!S_ISDIR(d.st_mode) || ::stat(parent.c_str(), &p) != 0 || p.st_dev != d.st_dev)
        beside = false;
      if (beside && is_working_folder_or_above(full)) beside = false;
      tidy_folder(full);
    }
  }
  if (beside) {
    // What killed runs into this folder left beside it.
    for (const auto& e : fs::directory_iterator(parent, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("." + name + ".tmp-", 0) == 0 && left_by_a_dead_process(n))
        fs::remove_all(e.path(), ec);
    }
    staging_ = parent / ("." + name + ".tmp" + unique_suffix());
    if (!fs::create_directory(staging_, ec) || ec) beside = false;
  }
  staging_beside_ = beside;
  if (!beside) {
    make_folder(dir_);
    tidy_folder(dir_);
    staging_ = dir_ / (".tsp-out.tmp" + unique_suffix());
    if (!fs::create_directory(staging_, ec) || ec)
      throw OutputError(dir_.string() + ": cannot write in the output folder: " +
                        (ec ? ec.message() : std::string("exists")));
  }
}

// Completes the journals and removes the temporaries that killed runs left
// in `dir`, once per set and folder.
void OutputSet::tidy_folder(const fs::path& dir) {
  const fs::path d = folder_itself(dir);
  if (std::find(tidied_.begin(), tidied_.end(), d) != tidied_.end()) return;
  tidied_.push_back(d);
  std::error_code ec;
  std::vector<fs::path> journals, stale;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string n = e.path().filename().string();
    if (!left_by_a_dead_process(n)) continue;
    (n.rfind(kJournal, 0) == 0 ? journals : stale).push_back(e.path());
  }
  for (const fs::path& j : journals)
    complete_journal(j);
  for (const fs::path& t : stale)
    fs::remove_all(t, ec);
}

void OutputSet::make_folder_of(const std::string& name) {
  const fs::path folder = path_of(name).parent_path();
  make_folder(folder.empty() ? fs::path(".") : folder);
  if (staging_.empty()) tidy_folder(folder.empty() ? fs::path(".") : folder);
}

void OutputSet::make_folder(const fs::path& dir, fs::path named) {
  if (named.empty()) named = dir;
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
      throw OutputError(named.string() + ": cannot create output folder: " + ec.message());
    }
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    undo();
    throw OutputError(named.string() + ": output folder is not writable: " + why);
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
  if (!staging_.empty()) fs::remove_all(staging_, ec);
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
  if (!staging_.empty()) {
    // The staged folder's file has the final name (writers pick the format
    // from the extension).
    s.temp = staging_ / name;
  } else {
    const fs::path folder = s.final.parent_path();
    std::error_code ec;
    if (fs::is_directory(folder.empty() ? fs::path(".") : folder, ec))
      tidy_folder(folder.empty() ? fs::path(".") : folder);
    // A reserved file's writer picks the format from the extension: keep it last.
    s.temp = hidden_beside(s.final, ".tmp", reserved ? s.final.extension().string() : "");
  }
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
  const fs::path folder = (staging_.empty() ? path_of(name) : staging_ / name).parent_path();
  std::error_code ec;
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw OutputError(path_of(name).string() + ": folder " + path_of(name).parent_path().string() +
                      " does not exist");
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
  if (!(staging_beside_ && swap_folder_in())) commit_file_by_file();
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);  // the old folder, or links
  staged_.clear();
  created_dirs_.clear();
  committed_ = true;
}

// The staged folder in place of the output folder by one rename; false,
// with nothing changed, where that cannot be done.
bool OutputSet::swap_folder_in() {
  const fs::path target = folder_itself(dir_);
  std::error_code ec;
  if (!exists_here(target)) {
    pause_for_tests();
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0)
      return true;
    if (errno == EINVAL && ::rename(staging_.c_str(), target.c_str()) == 0) return true;
    if (errno != EEXIST && errno != ENOTEMPTY)
      throw OutputError(dir_.string() + ": cannot move into place: " + std::strerror(errno));
    // Made by another process meanwhile: as an existing folder.
  }
  struct stat old {};
  if (::lstat(target.c_str(), &old) != 0 || !S_ISDIR(old.st_mode)) return false;
  std::vector<std::string> names;
  for (const Staged& s : staged_) {
    const fs::path n = fs::path(s.name).lexically_normal();
    if (n.has_parent_path()) return false;
    names.push_back(n.string());
  }
  const auto ours = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  // The files the set does not replace stay: hard links to them go into the
  // staged folder. A folder inside is not linked: then file by file.
  struct Carried {
    std::string name;
    ino_t inode;
  };
  std::vector<Carried> carried;
  for (const auto& e : fs::directory_iterator(target, ec)) {
    const std::string n = e.path().filename().string();
    struct stat st {};
    if (::lstat(e.path().c_str(), &st) != 0) return false;
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) return false;
    if (ours(n) || left_by_a_dead_process(n)) continue;
    if (::link(e.path().c_str(), (staging_ / n).c_str()) != 0) return false;
    carried.push_back({n, st.st_ino});
  }
  if (ec) return false;
  ::chmod(staging_.c_str(), old.st_mode & 07777);
  pause_for_tests();
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0)
    return false;  // EINVAL: the file system cannot exchange
  pause_for_tests();
  // staging_ is the old folder now. What changed in it since the links were
  // made (another process's file) goes across; commit() removes the rest.
  const auto inode_of = [](const fs::path& p) -> ino_t {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 ? st.st_ino : 0;
  };
  for (const Carried& c : carried) {
    const ino_t now = inode_of(staging_ / c.name);
    if (now == 0 && inode_of(target / c.name) == c.inode) fs::remove(target / c.name, ec);
    if (now != 0 && now != c.inode) fs::rename(staging_ / c.name, target / c.name, ec);
  }
  for (const auto& e : fs::directory_iterator(staging_, ec)) {
    const std::string n = e.path().filename().string();
    const bool known = ours(n) || std::any_of(carried.begin(), carried.end(),
                                              [&](const Carried& c) { return c.name == n; });
    if (!known)
      ::renameat2(AT_FDCWD, e.path().c_str(), AT_FDCWD, (target / n).c_str(), RENAME_NOREPLACE);
  }
  return true;
}

// File by file, under a journal in each folder written to: a kill between
// two renames leaves it for the next set made on that folder to complete.
void OutputSet::commit_file_by_file() {
  std::error_code ec;
  const std::string suffix = unique_suffix();
  std::vector<fs::path> journals;
  for (Staged& s : staged_) {
    s.aside = hidden_beside(s.final, ".old");
    const fs::path folder =
        folder_itself(s.final.parent_path().empty() ? fs::path(".") : s.final.parent_path());
    const fs::path j = folder / (std::string(kJournal) + suffix);
    if (std::find(journals.begin(), journals.end(), j) == journals.end()) journals.push_back(j);
  }
  std::string text;
  for (const fs::path& j : journals)
    text.append("journal\t").append(escaped(j)).append("\n");
  for (const Staged& s : staged_)
    text.append("move\t")
        .append(escaped(fs::absolute(s.temp, ec)))
        .append("\t")
        .append(escaped(fs::absolute(s.final, ec)))
        .append("\t")
        .append(escaped(fs::absolute(s.aside, ec)))
        .append("\n");
  text.append("end\n");
  const auto remove_journals = [&] {
    std::error_code ignored;
    for (const fs::path& j : journals)
      fs::remove(j, ignored);
  };
  for (const fs::path& j : journals) {
    std::string why;
    if (!write_all(j, text, why)) {
      remove_journals();
      throw OutputError(j.string() + ": cannot write the commit's journal: " + why);
    }
  }
  try {
    install_all();
  } catch (...) {
    remove_journals();
    throw;
  }
  for (const Staged& s : staged_)
    if (!s.backup.empty()) fs::remove(s.backup, ec);
  remove_journals();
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
    pause_for_tests();
    fs::rename(s.final, s.aside, ec);
    if (ec) fail(s, "cannot move the old file aside", ec);
    s.backup = s.aside;
  }
  for (Staged& s : staged_) {
    std::error_code ec;
    pause_for_tests();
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

bool complete_interrupted_commits(const fs::path& input) {
  std::error_code ec;
  const fs::path folder =
      fs::is_directory(input, ec) ? input : (input.has_parent_path() ? input.parent_path() : ".");
  const fs::path d = folder_itself(folder);
  // Readers run on several threads in a batch; a folder is tidied once.
  static std::mutex mutex;
  static std::set<fs::path> looked_at;
  const std::lock_guard lock(mutex);
  if (!looked_at.insert(d).second) return false;
  std::vector<fs::path> journals;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(kJournal, 0) == 0 && left_by_a_dead_process(n)) journals.push_back(e.path());
  }
  for (const fs::path& j : journals)
    complete_journal(j);
  return !journals.empty();
}

}  // namespace tsp
