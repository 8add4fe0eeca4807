// Randomized mutation of real exports (byte flips, truncation, deleted, duplicated and
// garbage lines, NUL bytes): every reader and the cleaning must either succeed or throw a
// DataFormatError naming the file, never crash or throw anything else. Inputs that once broke
// them are kept in tests/data/indentation/fuzz/ and replayed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "calibrate/experiment/clean.hpp"
#include "calibrate/experiment/readers.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "tests/support/cli.hpp"

namespace aggfit::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(AGGFIT_SOURCE_DIR) / "tests/data/indentation";

// Empty when the file imports or is refused properly; else what went wrong.
std::string import_problem(const std::string& path) {
  try {
    const MeasuredCurve m = read_measured_curve(path, ImportFormat::kAuto);
    clean_curve(m, CleanOptions{});
  } catch (const DataFormatError& e) {
    const std::string w = e.what();
    if (w.rfind(path, 0) != 0) return "error does not start with the file name: " + w;
    if (w.find('\n') != std::string::npos) return "error is not one line: " + w;
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
  return "";
}

std::string mutate(std::string s, Random& r, std::string* what) {
  if (s.empty()) return s;
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(r.uniform() * static_cast<double>(n));
  };
  const int kind = static_cast<int>(r.uniform() * 7);
  const std::size_t at = pick(s.size());
  switch (kind) {
    case 0: {  // truncate
      *what = "truncate at " + std::to_string(at);
      s.resize(at);
      break;
    }
    case 1: {  // flip bytes
      *what = "flip bytes near " + std::to_string(at);
      for (int k = 0; k < 4; ++k) s[pick(s.size())] = static_cast<char>(pick(256));
      break;
    }
    case 2: {  // delete a line
      const std::size_t b = s.rfind('\n', at), e = s.find('\n', at);
      *what = "delete line at " + std::to_string(at);
      s.erase(b == std::string::npos ? 0 : b,
              e == std::string::npos ? std::string::npos : e - (b == std::string::npos ? 0 : b));
      break;
    }
    case 3: {  // duplicate a line
      const std::size_t b = s.rfind('\n', at), e = s.find('\n', at);
      const std::size_t from = b == std::string::npos ? 0 : b;
      const std::string line =
          s.substr(from, e == std::string::npos ? std::string::npos : e - from);
      *what = "duplicate line at " + std::to_string(at);
      s.insert(from, line);
      break;
    }
    case 4: {  // garbage text line
      *what = "insert garbage at " + std::to_string(at);
      s.insert(at, "\nnan\tinf\t-\t1e999\t,,;;\n");
      break;
    }
    case 5: {  // a NUL byte
      *what = "NUL at " + std::to_string(at);
      s[at] = '\0';
      break;
    }
    default: {  // digits swapped for letters in a stretch
      *what = "letters at " + std::to_string(at);
      for (std::size_t k = at; k < std::min(s.size(), at + 12); ++k)
        if (s[k] >= '0' && s[k] <= '9') s[k] = static_cast<char>('a' + (s[k] - '0'));
      break;
    }
  }
  return s;
}

TEST(Fuzz, MutatedRealExportsFailCleanly) {
  const char* sources[] = {"hysitron_RobinSteel0000LC.txt", "hysitron_Exp-50mN_0000.hld",
                           "triboscan12_steel_3col_cr.txt", "flat_punch_semicolon_comma.csv"};
  Random r(20261213);
  for (const char* name : sources) {
    const std::string original = read_all(kData / name);
    const fs::path out = test_temp("aggfit_fuzz_", std::string("mutant_") + name);
    // AGGFIT_FUZZ_ITERATIONS=20000 for a long local campaign; CI runs 60 per file.
    const char* env = std::getenv("AGGFIT_FUZZ_ITERATIONS");
    const int iterations = env ? std::atoi(env) : 60;
    for (int k = 0; k < iterations; ++k) {
      std::string what;
      std::string bytes = mutate(original, r, &what);
      if (r.uniform() < 0.3) bytes = mutate(bytes, r, &what);
      std::ofstream(out, std::ios::binary) << bytes;
      const std::string problem = import_problem(out.string());
      EXPECT_EQ(problem, "") << name << ": " << what;
      if (!problem.empty() && std::getenv("AGGFIT_FUZZ_KEEP"))
        std::ofstream(fs::path(std::getenv("AGGFIT_FUZZ_KEEP")) / (std::to_string(k) + "_" + name),
                      std::ios::binary)
            << bytes;
    }
  }
}

TEST(Fuzz, CorpusReplays) {
  // Each entry of tests/data/indentation/fuzz/README.md, with the error it must now give.
  const std::pair<const char*, const char*> corpus[] = {
      {"huge_point_count.txt", "cannot read the point count"},
      {"huge_section_count.hld", "cannot read the count of 'Test Data Points'"},
      {"huge_segment_points.hld", "only 2 points"},  // the bad count is ignored, then too short
  };
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kData / "fuzz")) {
    if (entry.path().extension() == ".md") continue;
    EXPECT_EQ(import_problem(entry.path().string()), "") << entry.path();
    ++files;
  }
  EXPECT_EQ(files, std::size(corpus));
  for (const auto& [name, expect] : corpus) {
    try {
      clean_curve(read_measured_curve((kData / "fuzz" / name).string(), ImportFormat::kAuto),
                  CleanOptions{});
      ADD_FAILURE() << name << " imported";
    } catch (const DataFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

TEST(Fuzz, FilesThatAreNotExports) {
  const fs::path dir = test_temp("aggfit_fuzz_", "");
  auto put = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  };
  struct Case {
    std::string path, expect;
  };
  const Case cases[] = {
      {put("empty.txt", ""), "file is empty"},
      {put("garbage.bin", std::string("\x7f"
                                      "ELF\x02\x01\x01\0\0\0",
                                      10)),
       "binary data"},
      {put("header_only.csv", "h [nm],F [uN],t [s]\n"), "no data records"},
      {put("no_force.csv", "h [nm],t [s]\n1,2\n"), "no force column"},
      {put("text_field.csv", "h [nm],F [uN]\n1,2\n3,abc\n"), "non-numeric value 'abc'"},
      {put("nan.csv", "h [nm],F [uN]\n1,2\n3,nan\n"), "non-finite value 'nan'"},
      {put("backwards.csv", "h [nm],F [uN],t [s]\n1,2,0.2\n3,4,0.1\n"), "time goes backwards"},
      {put("fields.csv", "h [nm],F [uN]\n1,2\n3\n"), "1 fields, the header has 2"},
      {put("wrong_unit.csv", "h [nm],F [nm]\n1,2\n"), "no force column"},
      {put("truncated.txt",
           "x\n\nNumber of Points = 10\nDepth (nm)\tLoad (uN)\tTime (s)\n1\t2\t0\n"),
       "promises 10 points"},
      {dir.string(), "is a directory"},
      {(dir / "missing.txt").string(), "cannot open"},
  };
  for (const Case& c : cases) {
    try {
      const MeasuredCurve m = read_measured_curve(c.path, ImportFormat::kAuto);
      clean_curve(m, CleanOptions{});
      ADD_FAILURE() << c.path << " imported";
    } catch (const DataFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(c.path, 0), 0u) << e.what();
    }
  }
  // Line numbers: the bad field is on line 3.
  try {
    read_measured_curve(cases[4].path, ImportFormat::kAuto);
  } catch (const DataFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("text_field.csv:3:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aggfit::testing
