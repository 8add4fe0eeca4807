// Number formatting for messages and files.
#pragma once

#include <charconv>
#include <string>

namespace aggfit {

// The shortest decimal text that reads back as exactly `v` ("4e-07", "0.17", "2200").
inline std::string shortest(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace aggfit
