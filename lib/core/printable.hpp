#pragma once
// Text from a file, made fit for a one-line message: control bytes (but tab)
// and bytes that are not UTF-8 written as \xNN (a NUL no longer ends the
// message, a CR or LF no longer breaks it), and a quoted value cut after 40
// bytes (a 1 MB cell no longer makes a 1 MB message).
//
//   printable("9.9\0" "87")     // 9.9\x0087
//   quoted_excerpt(cell)        // '1111111111111111111111111111111111111111...'

#include <cstddef>
#include <string>
#include <string_view>

namespace tsp {

inline std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char b = byte(i);
    // The length of a well-formed UTF-8 sequence starting here (1: ASCII, 0: none).
    std::size_t n = b < 0x80                   ? 1
                    : (b >= 0xc2 && b <= 0xdf) ? 2
                    : (b >= 0xe0 && b <= 0xef) ? 3
                    : (b >= 0xf0 && b <= 0xf4) ? 4
                                               : 0;
    for (std::size_t k = 1; k < n; ++k)
      if (i + k >= s.size() || (byte(i + k) & 0xc0) != 0x80) n = 0;
    if (n == 1 && (b >= 0x20 || b == '\t') && b != 0x7f) {  // a tab stays: it breaks no line
      out.push_back(s[i]);
    } else if (n > 1) {
      out.append(s.substr(i, n));
      i += n - 1;
    } else {
      const char* hex = "0123456789abcdef";
      out.append("\\x").push_back(hex[b >> 4]);
      out.push_back(hex[b & 15]);
    }
  }
  return out;
}

inline std::string quoted_excerpt(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string q = "'";
  q.append(printable(s.substr(0, kMax)));
  if (s.size() > kMax) q.append("...");
  return q.append("'");
}

}  // namespace tsp
