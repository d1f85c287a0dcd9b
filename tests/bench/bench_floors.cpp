// The floors scripts/bench sets each tool's throughput beside: what the
// machine does with the same bytes and nothing else.
//
//   bench_floors parse FILE...     a plain std::from_chars loop over the files'
//                                  text (mapped, as the tools read it): every
//                                  field that is a number parsed, the rest skipped
//   bench_floors write DIR FILE... the files' bytes written to DIR in 1 MiB
//                                  write() calls (the tools' block size or larger)
//
// Each prints one line, "parse|write SECONDS BYTES LINES", the median of
// RUNS (default 5) timings; LINES counts line ends.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace {

struct Mapped {
  const char* data = nullptr;
  std::size_t size = 0;
};

Mapped map_file(const char* path) {
  const int fd = ::open(path, O_RDONLY);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) {
    std::fprintf(stderr, "bench_floors: cannot read %s\n", path);
    std::exit(2);
  }
  Mapped m;
  m.size = static_cast<std::size_t>(st.st_size);
  if (m.size > 0) {
    void* p = ::mmap(nullptr, m.size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p == MAP_FAILED) {
      std::fprintf(stderr, "bench_floors: cannot map %s\n", path);
      std::exit(2);
    }
    m.data = static_cast<const char*>(p);
  }
  ::close(fd);
  return m;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// Every field between commas and line ends through from_chars; returns the
// sum of the numbers read, so that the loop is not optimised away.
double parse_loop(std::string_view text, std::size_t& lines) {
  double sum = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    const char* q = p;
    while (q < end && *q != ',' && *q != '\n')
      ++q;
    double v = 0;
    if (std::from_chars(p, q, v).ec == std::errc()) sum += v;
    if (q < end && *q == '\n') ++lines;
    p = q + 1;
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || (std::strcmp(argv[1], "parse") != 0 && std::strcmp(argv[1], "write") != 0)) {
    std::fprintf(stderr, "usage: bench_floors parse FILE... | bench_floors write DIR FILE...\n");
    return 2;
  }
  const int runs = std::getenv("RUNS") ? std::max(1, std::atoi(std::getenv("RUNS"))) : 5;
  const bool parse = std::strcmp(argv[1], "parse") == 0;
  const int first = parse ? 2 : 3;
  std::vector<Mapped> files;
  std::size_t bytes = 0;
  for (int i = first; i < argc; ++i) {
    files.push_back(map_file(argv[i]));
    bytes += files.back().size;
  }
  std::vector<double> times;
  std::size_t lines = 0;
  double sum = 0;
  for (int r = 0; r < runs; ++r) {
    if (parse) lines = 0;
    const double start = now();
    if (parse) {
      for (const Mapped& m : files)
        sum += parse_loop({m.data, m.size}, lines);
    } else {
      const std::string out = std::string(argv[2]) + "/bench_floors.tmp";
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) {
        std::fprintf(stderr, "bench_floors: cannot write %s\n", out.c_str());
        return 2;
      }
      constexpr std::size_t kBlock = 1 << 20;
      for (const Mapped& m : files) {
        for (std::size_t at = 0; at < m.size;) {
          const ssize_t n = ::write(fd, m.data + at, std::min(kBlock, m.size - at));
          if (n <= 0) {
            std::fprintf(stderr, "bench_floors: write failed\n");
            return 2;
          }
          at += static_cast<std::size_t>(n);
        }
      }
      ::close(fd);
      ::unlink(out.c_str());
    }
    times.push_back(now() - start);
  }
  if (!parse)
    for (const Mapped& m : files)
      lines += static_cast<std::size_t>(std::count(m.data, m.data + m.size, '\n'));
  std::printf("%s %.6f %zu %zu\n", argv[1], median(times), bytes, lines);
  if (sum == 1.2345) std::printf("#\n");  // keeps the sum, and so the parse, alive
  return 0;
}
