// FNV-1a, 64 bit: stable content hashes for journal keys (not cryptographic).
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>

namespace aggfit {

class Fnv1a {
 public:
  void add_bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h_ ^= p[k];
      h_ *= 1099511628211ull;
    }
  }
  void add(std::string_view s) {
    add_bytes(s.data(), s.size());
    add_bytes("\0", 1);
  }
  void add(double v) {  // bit pattern: 0.1 + 0.2 and 0.3 differ, as they should
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add_bytes(&bits, sizeof bits);
  }
  void add(std::int64_t v) { add_bytes(&v, sizeof v); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

}  // namespace aggfit
