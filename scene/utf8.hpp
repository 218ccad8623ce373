// Text from outside (a target's standard error, a driver's message) made valid UTF-8: every
// byte that does not begin or continue a well-formed sequence (RFC 3629: no overlong forms, no
// surrogates, at most U+10FFFF), and a sequence cut short (a tail kept from the middle of a
// character), becomes U+FFFD. JSON, JUnit and HTML then carry it as text.
#pragma once

#include <string>
#include <string_view>

namespace rasterproof {

inline std::string valid_utf8(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size() && !(n == 2 && b < 0xC2) && !(n == 4 && b > 0xF4);
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (ok && n == 3) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(b == 0xE0 && c1 < 0xA0) && !(b == 0xED && c1 >= 0xA0);  // overlong, surrogates
    }
    if (ok && n == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      ok = !(b == 0xF0 && c1 < 0x90) && !(b == 0xF4 && c1 >= 0x90);  // overlong, beyond U+10FFFF
    }
    if (ok) {
      o.append(s.substr(i, n));
      i += n;
    } else {
      o += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return o;
}

}  // namespace rasterproof
