#include "engine/io/particle_table.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>

#include "engine/core/errors.hpp"
#include "engine/core/units.hpp"

namespace aggfit {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r') {
      flush();
    } else {
      cur += c;
    }
  }
  flush();
  return out;
}

}  // namespace

std::vector<TableSphere> read_particle_table(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataFormatError(path + ": cannot open particle table");
  std::string line;
  std::size_t lineno = 0;
  Unit scale[4];
  bool diameter = false, have_header = false;
  std::vector<TableSphere> out;
  auto fail = [&](const std::string& msg) -> void {
    throw DataFormatError(path + ":" + std::to_string(lineno) + ": " + msg);
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    if (!have_header) {
      // Header: name [unit] name [unit] ... ; brackets may touch the name.
      std::vector<std::pair<std::string, std::string>> cols;
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',' ||
                                   line[i] == ';' || line[i] == '\r'))
          ++i;
        if (i >= line.size()) break;
        std::size_t s = i;
        while (i < line.size() && line[i] != '[' && line[i] != ' ' && line[i] != '\t' &&
               line[i] != ',' && line[i] != ';')
          ++i;
        std::string name = line.substr(s, i - s);
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::string unit;
        if (i < line.size() && line[i] == '[') {
          std::size_t e = line.find(']', i);
          if (e == std::string::npos) fail("unclosed '[' in header");
          unit = line.substr(i + 1, e - i - 1);
          i = e + 1;
        }
        cols.emplace_back(name, unit);
      }
      if (cols.empty()) continue;
      if (cols.size() != 4)
        fail("header must name 4 columns (x [unit] y [unit] z [unit] radius [unit])");
      const char* expected[3] = {"x", "y", "z"};
      for (int k = 0; k < 4; ++k) {
        if (k < 3 && cols[k].first != expected[k])
          fail(std::string("column ") + std::to_string(k + 1) + " must be '" + expected[k] +
               "', found '" + cols[k].first + "'");
        if (k == 3) {
          const std::string& n = cols[3].first;
          if (n == "d" || n == "diameter")
            diameter = true;
          else if (n != "r" && n != "radius")
            fail("column 4 must be 'radius' (or 'r', 'diameter', 'd'), found '" + n + "'");
        }
        if (cols[k].second.empty()) fail("column '" + cols[k].first + "' has no [unit]");
        try {
          Unit u = parse_unit(cols[k].second);
          if (!(u.dimension == dim::kLength))
            fail("column '" + cols[k].first + "': unit '" + cols[k].second + "' is not a length");
          scale[k] = u;
        } catch (const std::invalid_argument& e) {
          fail("column '" + cols[k].first + "': " + e.what());
        }
      }
      have_header = true;
      continue;
    }
    auto fields = split_fields(line);
    if (fields.empty()) continue;
    if (fields.size() != 4) fail("expected 4 values, found " + std::to_string(fields.size()));
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const std::string& f = fields[k];
      auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v[k]);
      if (ec != std::errc() || p != f.data() + f.size()) fail("'" + f + "' is not a number");
      v[k] = scale[k].convert(v[k]);
    }
    double r = diameter ? 0.5 * v[3] : v[3];
    if (!(r > 0.0)) fail("radius must be > 0");
    out.push_back({{v[0], v[1], v[2]}, r});
  }
  if (!have_header)
    throw DataFormatError(path + ": no header line (x [unit] y [unit] z [unit] radius [unit])");
  if (out.empty()) throw DataFormatError(path + ": no particles");
  return out;
}

}  // namespace aggfit
