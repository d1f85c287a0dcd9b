#include "batch.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <set>
#include <system_error>
#include <thread>

namespace tsp::cli {

namespace fs = std::filesystem;

std::vector<BatchInput> expand_batch_inputs(const std::vector<std::string>& args,
                                            const std::function<bool(const fs::path&)>& is_input,
                                            const std::function<bool(const fs::path&)>& is_member,
                                            const std::string& what) {
  std::vector<BatchInput> inputs;
  for (const std::string& arg : args) {
    std::error_code ec;
    if (!fs::is_directory(arg, ec) || is_input(arg)) {
      inputs.push_back({arg, "", "", ""});
      continue;
    }
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(arg, ec)) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.') continue;  // hidden, and OutputSet's temporaries
      if (is_member(e.path())) names.push_back(name);
    }
    if (ec) {
      inputs.push_back({arg, "", "", "cannot read the folder: " + ec.message()});
      continue;
    }
    if (names.empty()) {
      inputs.push_back({arg, "", "", "a folder without " + what});
      continue;
    }
    std::sort(names.begin(), names.end());
    for (const std::string& name : names)
      inputs.push_back({(fs::path(arg) / name).string(), "", "", ""});
  }
  return inputs;
}

const std::vector<std::string>& batch_log_extensions() {
  // The formats tsp reads (CSV of the contract and EuRoC, TUM as .txt or
  // .tum, PX4 ULog, ROS 1 bags, ROS 2 .db3); other files in a folder
  // (README.md, the runs' own outputs) are not logs.
  static const std::vector<std::string> ext = {".csv", ".txt", ".tum", ".ulg", ".bag", ".db3"};
  return ext;
}

bool is_log_folder(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(p, ec)) return false;
  if (fs::exists(p / "metadata.yaml", ec)) return true;
  for (const fs::directory_entry& e : fs::directory_iterator(p, ec))
    if (e.path().extension() == ".db3") return true;
  return false;
}

std::vector<BatchInput> expand_log_inputs(const std::vector<std::string>& args) {
  return expand_batch_inputs(
      args,
      [](const fs::path& p) {
        std::error_code ec;
        return !fs::is_directory(p, ec) || is_log_folder(p);
      },
      [](const fs::path& p) {
        std::error_code ec;
        return (fs::is_regular_file(p, ec) && has_extension(p, batch_log_extensions())) ||
               is_log_folder(p);
      },
      "logs (.csv, .txt, .tum, .ulg, .bag, .db3)");
}

void name_batch_outputs(std::vector<BatchInput>& inputs) {
  std::set<std::string> taken;
  for (BatchInput& in : inputs) {
    // "dir/" has an empty file name: the folder's own name is the last one.
    const fs::path p = fs::path(in.path).lexically_normal();
    std::string own = (p.has_filename() ? p : p.parent_path()).stem().string();
    if (own.empty() || own == "." || own == "..") own = "log";
    std::string name = own;
    for (int k = 2; taken.count(name); ++k)
      name = own + "-" + std::to_string(k);
    if (name != own) in.renamed = "'" + own + "' is taken by an earlier input";
    in.name = name;
    taken.insert(name);
  }
}

bool has_extension(const fs::path& path, const std::vector<std::string>& extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

unsigned default_jobs() {
  return std::max(1u, std::thread::hardware_concurrency());
}

void run_batch(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++)
      work(i);
  };
  const std::size_t threads = std::min<std::size_t>(std::max(1u, jobs), n);
  if (threads <= 1) return worker();
  std::vector<std::thread> pool;
  for (std::size_t k = 0; k < threads; ++k)
    pool.emplace_back(worker);
  for (std::thread& t : pool)
    t.join();
}

bool show_progress(bool quiet) {
  return !quiet && ::isatty(STDERR_FILENO);
}

ProgressBar::ProgressBar(std::string tool, std::size_t total, bool enabled)
    : tool_(std::move(tool)), total_(total), enabled_(enabled) {
  std::lock_guard<std::mutex> lock(mutex_);
  draw();
}

ProgressBar::~ProgressBar() {
  std::lock_guard<std::mutex> lock(mutex_);
  clear();
}

void ProgressBar::done() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  draw();
}

void ProgressBar::print(std::FILE* to, const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  clear();
  std::fprintf(to, "%s\n", line.c_str());
  std::fflush(to);
  draw();
}

void ProgressBar::draw() {
  if (!enabled_) return;
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = total_ ? done_ * kWidth / total_ : kWidth;
  std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", tool_.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), done_, total_);
  std::fflush(stderr);
}

void ProgressBar::clear() {
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

std::string failure_line(const std::string& path, const std::string& message) {
  if (message.rfind(path + ":", 0) == 0) return message;
  return path + ": " + message;
}

namespace {
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s)
    q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

std::string table_csv(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i)
      out.append(i ? "," : "").append(csv_cell(cells[i]));
    out += '\n';
  };
  line(header);
  for (const auto& r : rows)
    line(r);
  return out;
}

std::string table_text(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c)
    width[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c)
      width[c] = std::max(width[c], r[c].size());
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string l = " ";
    for (std::size_t c = 0; c < cells.size(); ++c)
      l.append(" ").append(cells[c]).append(c + 1 < cells.size() ? width[c] - cells[c].size() : 0,
                                            ' ');
    while (!l.empty() && l.back() == ' ')
      l.pop_back();
    out += l + '\n';
  };
  line(header);
  for (const auto& r : rows)
    line(r);
  return out;
}

}  // namespace tsp::cli
