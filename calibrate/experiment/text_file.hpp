// Reading instrument exports as text: whatever their line ends (LF, CRLF, bare CR) and
// encoding (ASCII, UTF-8, Latin-1 as older Hysitron software writes µ), with the checks every
// reader needs (missing, a directory, unreadable, empty, binary). Errors are DataFormatError
// naming the file, and the line where there is one.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace aggfit {

struct TextLine {
  std::size_t number = 0;  // 1-based
  std::string text;        // UTF-8, without its line end
};

struct TextFile {
  std::string path;
  std::vector<TextLine> lines;
  std::string encoding;     // "ASCII", "UTF-8" or "Latin-1"
  std::string line_ending;  // "LF", "CRLF", "CR", "mixed" or "none"
};

// Reads and decodes `path`. Throws DataFormatError for a missing, unreadable or empty file, a
// directory, or binary content (NUL or control bytes).
TextFile read_text_file(const std::string& path);

// Decodes bytes already read (`path` names them in errors): the checks after opening.
TextFile decode_text(std::string bytes, const std::string& path);

// "path:line: what" (line 0: "path: what").
std::string located(const std::string& path, std::size_t line, const std::string& what);

// Splits at `sep`; with sep == '\0', at runs of tabs and spaces (leading/trailing ignored).
std::vector<std::string_view> split_fields(std::string_view s, char sep);

std::string_view trim(std::string_view s);

// Parses a whole field as a finite number ("1.5", "-2e-3"; with decimal_comma, "1,5").
// Returns false if the field is not a number; sets *non_finite for "nan", "inf" and overflow.
bool parse_number(std::string_view field, bool decimal_comma, double* value, bool* non_finite);

}  // namespace aggfit
