#include "calibrate/core/journal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calibrate/core/objective.hpp"
#include "engine/config/schema.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = s.find('\n', start);
    out.push_back(s.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

bool before(const JournalEntry& a, const JournalEntry& b) {
  if (a.candidate.order != b.candidate.order) return a.candidate.order < b.candidate.order;
  return a.key < b.key;
}

std::vector<JournalEntry> read_file(const std::string& path, std::uint64_t* config_hash,
                                    std::vector<std::string>* paths) {
  std::vector<JournalEntry> out;
  Hdf5File f(path, Hdf5File::Mode::kRead);
  if (config_hash) *config_hash = static_cast<std::uint64_t>(f.read_integers("/config_hash")[0]);
  if (paths) *paths = split_lines(f.read_string_attribute("/", "parameters"));
  const auto keys = f.read_integers("/key");
  const std::size_t n = keys.size();
  if (n == 0) return out;
  std::size_t xc = 0, cc = 0, fc = 0, oc = 0;
  const auto x = f.read_doubles("/x", &xc);
  const auto curve = f.read_doubles("/curve", &cc);
  const auto features = f.read_doubles("/features", &fc);
  // The curves' spreads over the seeds (since version 0.11; rows of NaN for one seed).
  std::size_t sc = 0;
  const auto curve_sd =
      f.exists("/curve_sd") ? f.read_doubles("/curve_sd", &sc) : std::vector<double>{};
  const auto objective = f.read_doubles("/objective");
  const auto wall = f.read_doubles("/wall_seconds");
  const auto seeds = f.read_integers("/seeds");
  const auto offsets = f.read_integers("/seed_offsets");
  const auto order = f.read_integers("/order");
  oc = order.size() / n;
  const auto status = split_lines(f.read_string_attribute("/", "status"));
  const auto phase = split_lines(f.read_string_attribute("/", "phase"));
  // Sizes and offsets agree before anything is indexed by them (a damaged or edited file).
  bool consistent = status.size() == n && phase.size() == n && offsets.size() == n + 1 &&
                    x.size() == n * xc && curve.size() == n * cc && features.size() == n * fc &&
                    objective.size() == n && wall.size() == n && order.size() == n * oc &&
                    (curve_sd.empty() || curve_sd.size() == n * sc) && offsets[0] == 0 &&
                    offsets[n] == static_cast<std::int64_t>(seeds.size());
  for (std::size_t i = 0; consistent && i < n; ++i) consistent = offsets[i] <= offsets[i + 1];
  if (!consistent) throw DataFormatError(path + ": inconsistent journal (sizes do not agree)");
  for (std::size_t i = 0; i < n; ++i) {
    JournalEntry e;
    e.key = static_cast<std::uint64_t>(keys[i]);
    e.candidate.x.assign(x.begin() + static_cast<long>(i * xc),
                         x.begin() + static_cast<long>((i + 1) * xc));
    e.candidate.seeds.assign(seeds.begin() + offsets[i], seeds.begin() + offsets[i + 1]);
    e.candidate.phase = phase[i];
    e.candidate.order.assign(order.begin() + static_cast<long>(i * oc),
                             order.begin() + static_cast<long>((i + 1) * oc));
    e.evaluation.status = parse_status_text(status[i], &e.evaluation.reason);
    e.evaluation.objective = objective[i];
    e.evaluation.curve.assign(curve.begin() + static_cast<long>(i * cc),
                              curve.begin() + static_cast<long>((i + 1) * cc));
    e.evaluation.features.assign(features.begin() + static_cast<long>(i * fc),
                                 features.begin() + static_cast<long>((i + 1) * fc));
    if (!curve_sd.empty() && e.evaluation.ok())
      e.evaluation.curve_sd.assign(curve_sd.begin() + static_cast<long>(i * sc),
                                   curve_sd.begin() + static_cast<long>((i + 1) * sc));
    // A finished run's curve is normalized by its F_max: finite or NaN (no data) and not all
    // zero. Anything else was damaged or edited, and would change objectives silently.
    if (e.evaluation.ok()) {
      bool some = false, sane = true;
      for (double v : e.evaluation.curve) {
        some = some || (v != 0.0 && v == v);
        sane = sane && !(std::fabs(v) > 1e3);
      }
      if (!some || !sane)
        throw DataFormatError(path + ": entry " + std::to_string(i) +
                              ": its curve is not a simulated curve (zeroed or out of range)");
    }
    // A journal of an aggfit with fewer features: the missing ones are unknown (NaN).
    e.evaluation.features.resize(kFeatureCount, std::nan(""));
    e.evaluation.wall_seconds = wall[i];
    e.evaluation.seeds = e.candidate.seeds.size();
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

Journal::Journal(std::string path, std::uint64_t config_hash, std::vector<std::string> paths,
                 std::string version)
    : path_(std::move(path)),
      config_hash_(config_hash),
      paths_(std::move(paths)),
      version_(std::move(version)) {
  if (path_.empty() || !std::filesystem::exists(path_)) return;
  std::uint64_t hash = 0;
  std::vector<std::string> stored;
  std::vector<JournalEntry> entries;
  try {
    entries = read_file(path_, &hash, &stored);
  } catch (const std::exception& e) {
    throw DataFormatError(path_ + ": cannot read the journal (" + e.what() +
                          "); move it away to start afresh");
  }
  // Another study's journal: refuse rather than overwrite what it holds.
  if (hash != config_hash_ || stored != paths_)
    throw ConfigError(path_ +
                      " belongs to another study (its model config or parameters differ); "
                      "write to another output directory or move the journal away");
  for (auto& e : entries) by_key_.emplace(e.key, std::move(e));
  loaded_ = by_key_.size();
}

std::optional<Evaluation> Journal::find(std::uint64_t key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = by_key_.find(key);
  if (it == by_key_.end()) return std::nullopt;
  return it->second.evaluation;
}

void Journal::add(std::uint64_t key, const Candidate& c, const Evaluation& e) {
  add(std::vector<JournalEntry>{{key, c, e}});
}

void Journal::add(std::vector<JournalEntry> entries) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool any = false;
  for (JournalEntry& e : entries) {
    if (e.evaluation.status == RunStatus::kCancelled) continue;
    e.evaluation.cached = false;
    for (char& ch : e.evaluation.reason)
      if (ch == '\n' || ch == '\r') ch = ' ';  // one line per entry in the file
    const std::uint64_t key = e.key;
    by_key_[key] = std::move(e);
    any = true;
  }
  if (any) write_locked();
}

std::vector<JournalEntry> Journal::entries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<JournalEntry> v;
  for (const auto& [k, e] : by_key_) v.push_back(e);
  std::sort(v.begin(), v.end(), before);
  return v;
}

std::vector<std::uint64_t> Journal::keys() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::uint64_t> v;
  v.reserve(by_key_.size());
  for (const auto& [k, e] : by_key_) v.push_back(k);
  return v;
}

std::size_t Journal::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return by_key_.size();
}

void Journal::write_locked() const {
  if (path_.empty()) return;
  std::vector<JournalEntry> v;
  for (const auto& [k, e] : by_key_) v.push_back(e);
  std::sort(v.begin(), v.end(), before);
  {
    Hdf5File f(path_, Hdf5File::Mode::kCreate);  // replaces the file at close()
    f.write_attribute("/", "content", "aggfit journal: every finished candidate");
    f.write_attribute("/", "code_version", version_);
    f.write_attribute("/", "parameters", join(paths_));
    f.write("/config_hash", std::vector<std::int64_t>{static_cast<std::int64_t>(config_hash_)});
    std::vector<std::int64_t> keys, seeds, offsets{0}, order;
    std::vector<double> x, curve, curve_sd, features, objective, wall;
    std::vector<std::string> status, phase;
    std::size_t oc = 0, cc = 0;
    for (const auto& e : v) {
      oc = std::max(oc, e.candidate.order.size());
      cc = std::max(cc, e.evaluation.curve.size());
    }
    for (const auto& e : v) {
      keys.push_back(static_cast<std::int64_t>(e.key));
      x.insert(x.end(), e.candidate.x.begin(), e.candidate.x.end());
      seeds.insert(seeds.end(), e.candidate.seeds.begin(), e.candidate.seeds.end());
      offsets.push_back(static_cast<std::int64_t>(seeds.size()));
      for (std::size_t k = 0; k < oc; ++k)
        order.push_back(k < e.candidate.order.size() ? e.candidate.order[k] : 0);
      for (std::size_t k = 0; k < cc; ++k)
        curve.push_back(k < e.evaluation.curve.size() ? e.evaluation.curve[k] : 0.0);
      for (std::size_t k = 0; k < cc; ++k)
        curve_sd.push_back(k < e.evaluation.curve_sd.size() ? e.evaluation.curve_sd[k]
                                                            : std::nan(""));
      features.insert(features.end(), e.evaluation.features.begin(), e.evaluation.features.end());
      objective.push_back(e.evaluation.objective);
      wall.push_back(e.evaluation.wall_seconds);
      status.push_back(e.evaluation.status_text());
      phase.push_back(e.candidate.phase);
    }
    f.write("/key", keys);
    f.write("/x", x, paths_.size(), si_units_of(engine_schema(), paths_));
    f.write("/seeds", seeds);
    f.write("/seed_offsets", offsets);
    f.write("/order", order, std::max<std::size_t>(oc, 1));
    // The target's normalization (data.h5 /grid and /mean say which).
    f.write("/curve", curve, std::max<std::size_t>(cc, 1), "normalized force, as the target");
    f.write("/curve_sd", curve_sd, std::max<std::size_t>(cc, 1), "normalized force, as the target");
    f.write("/features", features, kFeatureCount, feature_units());
    f.write("/objective", objective, 1, "1");
    f.write("/wall_seconds", wall, 1, "s");
    f.write_attribute("/", "status", join(status));
    f.write_attribute("/", "phase", join(phase));
    f.write_attribute(
        "/", "feature_names",
        join(std::vector<std::string>(std::begin(kFeatureNames), std::end(kFeatureNames))));
    f.close();
  }
}

std::vector<JournalEntry> Journal::read(const std::string& path, std::vector<std::string>* paths) {
  try {
    return read_file(path, nullptr, paths);
  } catch (const DataFormatError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataFormatError(path + ": cannot read the journal (" + e.what() + ")");
  }
}

}  // namespace aggfit
