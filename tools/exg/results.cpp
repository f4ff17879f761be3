#include "tools/exg/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "tools/exg/stats.hpp"

namespace exg::results {

namespace {

double seconds_of(const msg::Time& t) { return t.sec + 1e-9 * t.nanosec; }

std::string format(const char* fmt, double a, double b = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

// The fields a summary or a report reads; a line without one cannot be counted.
const char* const kRequired[] = {"seed", "reposer", "success", "failure_reason", "actions", "goal_flow",
                                 "stage_seconds"};

}  // namespace

double lowest_corner_height(const msg::GroundTruth& t) {
  const auto& q = t.box_pose.orientation;
  const Eigen::Matrix3d R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  const double half[3] = {t.box_size.x / 2, t.box_size.y / 2, t.box_size.z / 2};
  double low = t.box_pose.position.z;
  for (int i = 0; i < 3; ++i) low -= std::abs(R(2, i)) * half[i];
  return low - t.floor_z;
}

HoldVerdict judge_hold(const std::vector<msg::GroundTruth>& samples, const SuccessRule& rule) {
  HoldVerdict v;
  if (samples.empty()) {
    v.why_not = "no ground truth was seen";
    return v;
  }
  auto lifted = [&](const msg::GroundTruth& t) { return lowest_corner_height(t) >= rule.min_height_m; };
  for (const auto& t : samples) v.max_height_m = std::max(v.max_height_m, lowest_corner_height(t));
  // The last unbroken stretch of samples lifted and between the pads.
  std::size_t first = samples.size();
  while (first > 0 && lifted(samples[first - 1]) && samples[first - 1].box_between_pads) --first;
  if (first < samples.size())
    v.held_s = seconds_of(samples.back().header.stamp) - seconds_of(samples[first].header.stamp);
  v.held = first < samples.size() && v.held_s >= rule.min_hold_s - 1e-9;
  if (v.held) return v;
  const msg::GroundTruth& end = samples.back();
  if (v.max_height_m < rule.min_height_m)
    v.why_not = format("the box's lowest corner never rose %.0f mm above the floor (at most %.0f mm)",
                       1000 * rule.min_height_m, 1000 * v.max_height_m);
  else if (first == samples.size())
    v.why_not = format("at the end the box's lowest corner was %.0f mm above the floor",
                       1000 * std::max(0.0, lowest_corner_height(end))) +
                (end.box_between_pads ? "" : ", not between the pads");
  else
    v.why_not = format("held %.2f s of the %.2f s needed", v.held_s, rule.min_hold_s);
  return v;
}

std::string to_string(msg::Certification c) {
  switch (c) {
    case msg::Certification::UNGRASPABLE: return "ungraspable";
    case msg::Certification::GRASPABLE: return "graspable";
    default: return "could_not_tell";
  }
}

std::string certification_of(const json& line) {
  if (line.contains("certification")) return line["certification"].get<std::string>();
  // Before the three outcomes: `certified` was false for excluded and failed alike.
  if (line.value("certified", false)) return "ungraspable";
  return line.value("failure_reason", "") == "not_certified" ? "graspable" : "could_not_tell";
}

json without_timing(json line) {
  line.erase("stage_seconds");
  line.erase("job");
  line.erase("interruptions");  // a lost component is the machine's doing; the retry's result stands
  if (line.contains("actions"))
    for (auto& a : line["actions"]) a.erase("decision_s");
  return line;
}

ResultsFile read_results(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ResultsFile out;
  std::size_t begin = 0;
  for (int number = 1; begin < all.size(); ++number) {
    const std::size_t end = all.find('\n', begin);
    const bool last = end == std::string::npos || all.find_first_not_of(" \t\r\n", end) == std::string::npos;
    const std::string text = all.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    begin = end == std::string::npos ? all.size() : end + 1;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(number);
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      // A run killed mid-write leaves only its last line torn, and without a newline.
      if (last && end == std::string::npos) {
        out.torn_last_line = true;
        break;
      }
      throw std::runtime_error(where + ": not a JSON object (" + text.substr(0, 60) +
                               (text.size() > 60 ? "..." : "") + ")");
    }
    if (j.contains("provenance")) {
      out.provenance.push_back(std::move(j["provenance"]));
      continue;
    }
    for (const char* field : kRequired)
      if (!j.contains(field)) throw std::runtime_error(where + ": the result has no '" + field + "'");
    if (!j.contains("certification") && !j.contains("certified"))
      throw std::runtime_error(where + ": the result has no 'certification'");
    if (!j["seed"].is_number_unsigned()) throw std::runtime_error(where + ": 'seed' is not a non-negative integer");
    if (j.contains("certification")) {
      const json& c = j["certification"];
      if (!c.is_string() || (c != "ungraspable" && c != "graspable" && c != "could_not_tell"))
        throw std::runtime_error(where + ": 'certification' is not ungraspable, graspable or could_not_tell");
    }
    if (j.contains("box_size")) {
      const json& b = j["box_size"];
      if (!b.is_array() || b.size() != 3 || !std::all_of(b.begin(), b.end(), [](const json& x) { return x.is_number(); }))
        throw std::runtime_error(where + ": 'box_size' is not three numbers");
    }
    if (!j["success"].is_boolean()) throw std::runtime_error(where + ": 'success' is not true or false");
    if (!j["actions"].is_array()) throw std::runtime_error(where + ": 'actions' is not a list");
    j["source"] = where;
    out.lines.push_back(std::move(j));
  }
  return out;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto number = [&](const std::string& part) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 6)
      throw std::invalid_argument("--shard '" + text + "': expected K/N, e.g. 1/2 (the first of two shards)");
    return std::stoi(part);
  };
  if (slash == std::string::npos) number("");
  const Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw std::invalid_argument("--shard '" + text + "': K must be from 1 to N");
  return s;
}

std::vector<uint64_t> shard_of(const std::vector<uint64_t>& seeds, Shard shard) {
  std::vector<uint64_t> out;
  for (std::size_t i = shard.index - 1; i < seeds.size(); i += shard.count) out.push_back(seeds[i]);
  return out;
}

ResultsFile merge_results(const std::vector<std::string>& paths) {
  ResultsFile out;
  std::map<uint64_t, std::size_t> at;  // seed -> index in out.lines
  for (const auto& p : paths) {
    ResultsFile f = read_results(p);
    out.torn_last_line = out.torn_last_line || f.torn_last_line;
    for (auto& prov : f.provenance) out.provenance.push_back(std::move(prov));
    for (auto& line : f.lines) {
      const uint64_t seed = line["seed"].get<uint64_t>();
      auto [it, fresh] = at.emplace(seed, out.lines.size());
      if (fresh) {
        out.lines.push_back(std::move(line));
        continue;
      }
      json a = without_timing(out.lines[it->second]), b = without_timing(line);
      a.erase("source");
      b.erase("source");
      if (a != b)
        throw std::runtime_error("seed " + std::to_string(seed) + " has two different results: " +
                                 out.lines[it->second]["source"].get<std::string>() + " (" + outcome_of(a) + ") and " +
                                 line["source"].get<std::string>() + " (" + outcome_of(b) + ")");
    }
  }
  return out;
}

std::string outcome_of(const json& line) {
  const std::string cert = certification_of(line);
  const std::string reason = line.value("failure_reason", "");
  if (cert == "graspable") return "graspable at the start (excluded)";
  if (cert == "could_not_tell") return "could_not_tell: " + (reason.empty() ? std::string("unknown") : reason);
  if (line.value("success", false)) return "success";
  return reason.empty() ? "not_held" : reason;
}

Summary summarize(const std::vector<json>& lines) {
  Summary s;
  for (const auto& j : lines) {
    ++s.episodes;
    for (const auto& a : j["actions"])
      if (a.contains("decision_s")) s.decision_s.push_back(a["decision_s"].get<double>());
    const std::string cert = certification_of(j);
    if (cert == "graspable") {
      ++s.graspable;
      continue;
    }
    (cert == "ungraspable" ? s.ungraspable : s.could_not_tell)++;
    const bool ok = cert == "ungraspable" && j["success"].get<bool>();
    s.successes += ok;
    ++s.outcomes[outcome_of(j)];
    if (j.contains("executive_grasped") && j["executive_grasped"].get<bool>() != ok && cert == "ungraspable")
      ++s.disagreements;
    if (!j.contains("box_size") || j["box_size"].size() != 3) continue;  // lost before the sim said
    const auto& sz = j["box_size"];
    auto add = [&](std::map<std::string, Tally>& m, const std::string& k) { m[k].successes += ok, ++m[k].trials; };
    add(s.by_size, cli::bin_label(std::max(sz[0].get<double>(), sz[1].get<double>()), 0.10, 0.05));
    add(s.by_friction, cli::bin_label(j.value("friction", 0.0), 0.3, 0.1));
    const double volume = sz[0].get<double>() * sz[1].get<double>() * sz[2].get<double>();
    if (volume > 0) add(s.by_density, cli::bin_label(j.value("box_mass", 0.0) / volume, 50, 30));
  }
  return s;
}

std::string format_summary(const Summary& s) {
  std::ostringstream o;
  const auto [lo, hi] = cli::wilson_interval(s.successes, s.denominator());
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%d episodes: %d ungraspable at the start, %d could not tell (failures, counted), %d graspable at the "
                "start (excluded)\n",
                s.episodes, s.ungraspable, s.could_not_tell, s.graspable);
  o << buf;
  std::snprintf(buf, sizeof buf, "grasp success: %d/%d = %.1f%% (95%% Wilson interval %.1f%% .. %.1f%%)\n", s.successes,
                s.denominator(), s.denominator() ? 100.0 * s.successes / s.denominator() : 0.0, 100 * lo, 100 * hi);
  o << buf;
  o << "by outcome:\n";
  for (const auto& [r, c] : s.outcomes) {
    std::snprintf(buf, sizeof buf, "  %-40s %d\n", r.c_str(), c);
    o << buf;
  }
  if (s.disagreements)
    o << "  (the executive's own grasp judgement differed from the evaluator's on " << s.disagreements
      << " episodes)\n";
  o << "success by the box's longer footprint edge (m):\n";
  for (const auto& [b, v] : s.by_size) {
    std::snprintf(buf, sizeof buf, "  %-28s %d/%d\n", b.c_str(), v.successes, v.trials);
    o << buf;
  }
  o << "success by table and bin friction:\n";
  for (const auto& [b, v] : s.by_friction) {
    std::snprintf(buf, sizeof buf, "  %-28s %d/%d\n", b.c_str(), v.successes, v.trials);
    o << buf;
  }
  if (!s.decision_s.empty()) {
    std::vector<double> d = s.decision_s;
    std::sort(d.begin(), d.end());
    std::snprintf(buf, sizeof buf, "re-posing decisions: %zu, median %.3f s, 90th percentile %.3f s\n", d.size(),
                  d[d.size() / 2], d[std::min(d.size() - 1, d.size() * 9 / 10)]);
    o << buf;
  }
  return o.str();
}

}  // namespace exg::results
