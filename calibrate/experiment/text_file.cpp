#include "calibrate/experiment/text_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "engine/core/errors.hpp"

namespace aggfit {
namespace {

// Length of the UTF-8 sequence starting at s[i], or 0 if it is not valid UTF-8.
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0 && c >= 0xC2)
    n = 2;
  else if ((c & 0xF0) == 0xE0)
    n = 3;
  else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
    n = 4;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  return n;
}

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string latin1_to_utf8(const std::string& s) {
  std::string out;
  out.reserve(s.size() + s.size() / 16);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out.push_back(ch);
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

}  // namespace

std::string located(const std::string& path, std::size_t line, const std::string& what) {
  if (line == 0) return path + ": " + what;
  return path + ":" + std::to_string(line) + ": " + what;
}

TextFile read_text_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw DataFormatError(located(path, 0, std::string("cannot open: ") + std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw DataFormatError(located(path, 0, "is a directory, not a file"));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw DataFormatError(located(path, 0, std::string("cannot open: ") + std::strerror(errno)));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw DataFormatError(located(path, 0, "read error"));
  return decode_text(std::move(bytes), path);
}

TextFile decode_text(std::string bytes, const std::string& path) {
  if (bytes.empty()) throw DataFormatError(located(path, 0, "file is empty"));
  TextFile file;
  file.path = path;
  bool ascii = true;
  std::size_t line = 1;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == '\n' || (c == '\r' && (i + 1 == bytes.size() || bytes[i + 1] != '\n'))) ++line;
    if (c >= 0x80) ascii = false;
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      throw DataFormatError(
          located(path, line, std::string("binary data (byte ") + hex + "): not a text export"));
    }
  }
  std::string text;
  if (ascii) {
    file.encoding = "ASCII";
    text = std::move(bytes);
  } else if (valid_utf8(bytes)) {
    file.encoding = "UTF-8";
    text = std::move(bytes);
  } else {
    file.encoding = "Latin-1";
    text = latin1_to_utf8(bytes);
  }
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // BOM

  std::size_t lf = 0, crlf = 0, cr = 0;
  std::string current;
  std::size_t number = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
        ++crlf;
        ++i;
      } else if (c == '\r') {
        ++cr;
      } else {
        ++lf;
      }
      file.lines.push_back({number++, std::move(current)});
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) file.lines.push_back({number, std::move(current)});
  const int kinds = (lf > 0) + (crlf > 0) + (cr > 0);
  file.line_ending = kinds == 0 ? "none" : kinds > 1 ? "mixed" : lf ? "LF" : crlf ? "CRLF" : "CR";
  return file;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  if (sep != '\0') {
    std::size_t start = 0;
    for (std::size_t i = 0; i <= s.size(); ++i) {
      if (i == s.size() || s[i] == sep) {
        out.push_back(trim(s.substr(start, i - start)));
        start = i + 1;
      }
    }
    return out;
  }
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) break;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool parse_number(std::string_view field, bool decimal_comma, double* value, bool* non_finite) {
  *non_finite = false;
  field = trim(field);
  if (field.empty()) return false;
  std::string buffer;
  if (decimal_comma) {
    buffer.assign(field);
    for (char& c : buffer)
      if (c == ',') c = '.';
    field = buffer;
  }
  if (field.front() == '+') field.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ptr != field.data() + field.size()) return false;
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && !std::isfinite(v))) {
    *non_finite = true;
    return false;
  }
  if (ec != std::errc()) return false;
  *value = v;
  return true;
}

}  // namespace aggfit
