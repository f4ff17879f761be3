// exg report FILE... --out DIR: one self-contained HTML page (plots as inline SVG,
// frames as inline PNG) from exg eval results files, viewable offline. Several files
// (shards of one benchmark) are merged, a seed once; the counting is
// tools/exg/results.hpp's, as exg eval's summary.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "components/sim/cloud.hpp"
#include "components/sim/world.hpp"
#include "planners/scene_facts.hpp"
#include "runtime/foxglove/base64.hpp"
#include "tools/exg/cli_common.hpp"
#include "tools/exg/results.hpp"
#include "tools/exg/stats.hpp"

namespace exg::cli {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

struct ReportOptions {
  std::vector<std::string> files;
  std::string out = "out/report";
  int frames = 4;
};

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

// A bar chart of success rate per bin, as inline SVG.
std::string bars(const std::string& title, const std::map<std::string, std::pair<int, int>>& bins) {
  const int w = 420, h = 220, left = 40, bottom = 40;
  std::ostringstream s;
  s << "<figure><svg width='" << w << "' height='" << h << "' xmlns='http://www.w3.org/2000/svg'>"
    << "<line x1='" << left << "' y1='" << h - bottom << "' x2='" << w << "' y2='" << h - bottom << "' stroke='#333'/>"
    << "<line x1='" << left << "' y1='10' x2='" << left << "' y2='" << h - bottom << "' stroke='#333'/>"
    << "<text x='4' y='16' font-size='10'>100%</text><text x='14' y='" << h - bottom << "' font-size='10'>0%</text>";
  const int n = std::max<int>(1, static_cast<int>(bins.size()));
  const double bw = (w - left - 10.0) / n;
  int i = 0;
  for (const auto& [label, v] : bins) {
    const double rate = v.second ? static_cast<double>(v.first) / v.second : 0;
    const double bh = rate * (h - bottom - 10);
    const double x = left + 5 + i * bw;
    s << "<rect x='" << x << "' y='" << h - bottom - bh << "' width='" << bw - 8 << "' height='" << bh
      << "' fill='#3b7dd8'/><text x='" << x << "' y='" << h - bottom + 14 << "' font-size='9'>" << html_escape(label)
      << "</text><text x='" << x << "' y='" << h - bottom + 26 << "' font-size='9'>" << v.first << "/" << v.second
      << "</text>";
    ++i;
  }
  s << "</svg><figcaption>" << html_escape(title) << "</figcaption></figure>";
  return s.str();
}

// Goal flow of each episode over its re-posing steps, as inline SVG polylines:
// green for episodes that ended grasped, grey for the rest.
std::string flow_lines(const std::vector<json>& rows) {
  const int w = 640, h = 260, left = 44, bottom = 30;
  double top = 0.05;
  std::size_t steps = 1;
  for (const auto& j : rows) {
    top = std::max(top, j.value("initial_goal_flow", 0.0));
    for (const auto& f : j["goal_flow"]) top = std::max(top, f.get<double>());
    steps = std::max(steps, j["goal_flow"].size());
  }
  top = std::min(top, 0.2);  // a box knocked far off would flatten every other line; it sits on the top edge
  auto x = [&](std::size_t k) { return left + (w - left - 10.0) * static_cast<double>(k) / static_cast<double>(steps); };
  auto y = [&](double f) { return (h - bottom) - (h - bottom - 10.0) * std::min(f, top) / top; };
  std::ostringstream s;
  s << "<figure><svg width='" << w << "' height='" << h << "' xmlns='http://www.w3.org/2000/svg'>"
    << "<line x1='" << left << "' y1='" << h - bottom << "' x2='" << w << "' y2='" << h - bottom << "' stroke='#333'/>"
    << "<line x1='" << left << "' y1='10' x2='" << left << "' y2='" << h - bottom << "' stroke='#333'/>"
    << "<text x='2' y='16' font-size='10'>" << static_cast<int>(top * 1000) << " mm</text><text x='" << left
    << "' y='" << h - 8 << "' font-size='10'>start</text><text x='" << w - 60 << "' y='" << h - 8
    << "' font-size='10'>step " << steps << "</text>";
  for (const auto& j : rows) {
    if (results::certification_of(j) == "graspable" || j["goal_flow"].empty()) continue;
    s << "<polyline fill='none' stroke-width='1' stroke='" << (j.value("success", false) ? "#2a9d4a" : "#999")
      << "' stroke-opacity='0.6' points='" << x(0) << "," << y(j.value("initial_goal_flow", 0.0));
    std::size_t k = 0;
    for (const auto& f : j["goal_flow"]) s << " " << x(++k) << "," << y(f.get<double>());
    s << "'/>";
  }
  s << "</svg><figcaption>goal flow after each re-posing step (green: grasped in the end)</figcaption></figure>";
  return s.str();
}

// One row per episode: what became of it and why, in seed order, and its recording
// (exg eval --record) linked relative to the report in `report_dir`.
std::string episode_table(std::vector<json> rows, const std::string& report_dir) {
  std::sort(rows.begin(), rows.end(), [](const json& a, const json& b) { return a["seed"] < b["seed"]; });
  std::ostringstream s;
  const bool recorded = std::any_of(rows.begin(), rows.end(), [](const json& j) { return j.contains("recording"); });
  s << "<table><tr><th>seed</th><th>outcome</th><th>reason</th><th>steps</th><th>decision time (s)</th>"
    << (recorded ? "<th>recording</th>" : "") << "</tr>";
  for (const auto& j : rows) {
    double decide = 0;
    for (const auto& a : j["actions"]) decide += a.value("decision_s", 0.0);
    std::string why = j.value("failure_detail", "");
    if (j.contains("evaluator")) why = "evaluator: " + j["evaluator"].get<std::string>() + (why.empty() ? "" : "; " + why);
    char t[32];
    std::snprintf(t, sizeof t, "%.2f", decide);
    s << "<tr><td>" << j["seed"].get<uint64_t>() << "</td><td>" << html_escape(results::outcome_of(j)) << "</td><td>"
      << html_escape(why.size() > 160 ? why.substr(0, 160) + "..." : why) << "</td><td>" << j["actions"].size()
      << "</td><td>" << t << "</td>";
    if (recorded) {
      s << "<td>";
      if (j.contains("recording")) {
        const fs::path file = j["recording"].get<std::string>();
        const std::string link = fs::relative(fs::absolute(file), fs::absolute(report_dir)).string();
        s << "<a href='" << html_escape(link) << "'>" << html_escape(file.filename().string()) << "</a>";
      }
      s << "</td>";
    }
    s << "</tr>";
  }
  s << "</table>";
  return s.str();
}

// One line on the depth the cameras gave: perfect, or the sensor model's main figures.
std::string depth_sensor_line(const json& p) {
  if (!p.contains("depth_sensor")) {
    // Runs before the record kept the model: the sim's parameter, or perfect depth.
    const json sim = p.contains("parameters") ? p["parameters"].value("sim", json::object()) : json::object();
    return sim.contains("depth_sensor_file") ? "from " + sim["depth_sensor_file"].get<std::string>()
                                             : "perfect (the sim had no sensor model)";
  }
  const json& d = p["depth_sensor"];
  if (d.contains("error")) return "unknown: " + d["error"].get<std::string>();
  if (!d.value("noise", false)) return "perfect (" + d.value("file", "?") + ")";
  char line[400];
  std::snprintf(line, sizeof line,
                "noisy: axial %.2f mm at 1 m (x z^2), missing pixels at edges and beyond %.0f deg, %.1f mm steps, "
                "calibration error %.1f mm and %.2f deg a camera (%s)",
                1e3 * d.value("axial_noise_at_1m_m", 0.0), d.value("grazing_limit_deg", 0.0), 1e3 * d.value("depth_unit_m", 0.0),
                1e3 * d.value("calibration_translation_m", 0.0), d.value("calibration_rotation_deg", 0.0),
                d.value("file", "?").c_str());
  return line;
}

// What ran, from each exg eval run's provenance record.
std::string provenance_section(const std::vector<json>& records) {
  std::ostringstream s;
  s << "<h2>Provenance</h2>";
  if (records.empty()) return s.str() + "<p>The results files say nothing of what ran (written before provenance was kept).</p>";
  for (const auto& p : records) {
    s << "<table><tr><th>commit</th><td>" << html_escape(p.value("commit", "?"))
      << (p.value("uncommitted_changes", false) ? " (with uncommitted changes)" : "") << "</td></tr><tr><th>command</th><td><code>"
      << html_escape(p.value("command", "?")) << "</code></td></tr><tr><th>launch file</th><td>"
      << html_escape(p.value("launch", "?")) << "</td></tr><tr><th>depth sensor</th><td>" << html_escape(depth_sensor_line(p))
      << "</td></tr></table><details><summary>parameters of every component</summary><table>";
    if (p.contains("parameters"))
      for (const auto& [component, params] : p["parameters"].items())
        for (const auto& [name, value] : params.items())
          s << "<tr><td>" << html_escape(component) << "</td><td>" << html_escape(name) << "</td><td>"
            << html_escape(value.is_string() ? value.get<std::string>() : value.dump()) << "</td></tr>";
    s << "</table></details>";
  }
  return s.str();
}

void report(const ReportOptions& o) {
  const results::ResultsFile merged = results::merge_results(o.files);
  const std::vector<json>& rows = merged.lines;
  std::string sources;
  for (const auto& f : o.files) sources += (sources.empty() ? "" : ", ") + f;
  if (merged.torn_last_line) std::cerr << "warning: a torn last line was skipped\n";
  if (rows.empty()) throw CliError(sources + " has no result lines");
  const results::Summary sum = results::summarize(rows);
  std::map<std::string, std::pair<double, int>> stage_time;
  for (const auto& j : rows)
    for (auto& [stage, t] : j["stage_seconds"].items()) {
      stage_time[stage].first += t.get<double>();
      ++stage_time[stage].second;
    }
  const auto [lo, hi] = wilson_interval(sum.successes, sum.denominator());

  fs::create_directories(o.out);
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset='utf-8'><title>exgrasp report</title><style>"
       "body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}figure{display:inline-block;margin:1em}"
       "img{width:240px;border:1px solid #ccc}.strip{white-space:nowrap;overflow-x:auto}.strip figure{margin:0 4px}"
       ".strip p{margin:1em 0 0}</style></head><body>";
  h << "<h1>exgrasp evaluation</h1><p>" << html_escape(sources) << ": " << rows.size() << " episodes, reposer "
    << html_escape(rows.front().value("reposer", "?")) << "</p>";
  h << "<h2>Summary</h2><table><tr><th>episodes</th><td>" << sum.episodes
    << "</td></tr><tr><th>ungraspable at the start (the benchmark)</th><td>" << sum.ungraspable
    << "</td></tr><tr><th>could not tell (failures before certification, counted)</th><td>" << sum.could_not_tell
    << "</td></tr><tr><th>graspable at the start (excluded)</th><td>" << sum.graspable
    << "</td></tr><tr><th>grasp success</th><td>" << sum.successes << "/" << sum.denominator() << " = "
    << (sum.denominator() ? 100.0 * sum.successes / sum.denominator() : 0.0) << "% (95% Wilson interval " << 100 * lo
    << "% .. " << 100 * hi << "%)</td></tr></table>"
    << "<p>Success is the evaluator's, from the ground truth: the box's lowest corner at least 5 cm above the bin floor "
       "and between the pads through the last second of the episode, sampled every 20 ms of sim time.</p>";
  h << "<h3>Outcomes</h3><table>";
  for (const auto& [k, v] : sum.outcomes) h << "<tr><td>" << html_escape(k) << "</td><td>" << v << "</td></tr>";
  h << "</table><h3>Mean time per stage (s)</h3><table>";
  for (const auto& [k, v] : stage_time) h << "<tr><td>" << html_escape(k) << "</td><td>" << v.first / v.second << "</td></tr>";
  h << "</table><h2>Success against the physics</h2>";
  auto as_pairs = [](const std::map<std::string, results::Tally>& m) {
    std::map<std::string, std::pair<int, int>> out;
    for (const auto& [k, v] : m) out[k] = {v.successes, v.trials};
    return out;
  };
  h << bars("success by the box's longer footprint edge (m)", as_pairs(sum.by_size))
    << bars("success by friction", as_pairs(sum.by_friction)) << bars("success by density (kg/m³)", as_pairs(sum.by_density));
  h << "<h2>Goal flow over re-posing steps</h2>";
  std::map<std::string, std::pair<int, int>> by_steps;  // steps taken, among the grasped
  bool any_steps = false;
  for (const auto& j : rows) {
    any_steps = any_steps || !j["actions"].empty();
    if (j.value("success", false)) {
      const std::size_t n = j["actions"].size();
      ++by_steps[(n < 10 ? " " : "") + std::to_string(n)].first;
    }
  }
  int most = 0;  // bar heights relative to the tallest
  for (const auto& [k, v] : by_steps) most = std::max(most, v.first);
  for (auto& [k, v] : by_steps) v.second = most;
  if (!any_steps) {
    h << "<p>These episodes made no re-posing steps (reposer " << html_escape(rows.front().value("reposer", "?"))
      << ").</p>";
  } else {
    h << flow_lines(rows) << bars("grasped episodes by the re-posing steps they took (count / most in one bin)", by_steps);
  }

  // The first few episodes as strips of pictures: the start, rendered again from the
  // seed, then the scene at each moment the executive marked (the end of each push,
  // the lift), the arm as the robot knew it and the box as the ground truth had it.
  h << "<h2>Rollouts</h2>";
  sim::World world(planners::kSceneFile);
  sim::DepthCameras cams(world.model(), 640, 480, {"cam_front"});
  auto picture = [&](const std::string& name, const std::string& caption) {
    auto img = cams.render(world.data()).front();
    img.name = name;
    sim::write_camera_pngs(o.out + "/frames", img);
    std::ifstream png(o.out + "/frames/" + img.name + "_rgb.png", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
    h << "<figure><img alt='" << html_escape(caption) << "' src='data:image/png;base64," << foxglove::base64(bytes)
      << "'><figcaption>" << html_escape(caption) << "</figcaption></figure>";
  };
  for (int k = 0; k < o.frames && k < static_cast<int>(rows.size()); ++k) {
    const json& row = rows[k];
    const auto seed = row["seed"].get<uint64_t>();
    h << "<div class='strip'><p>seed " << seed << ": "
      << html_escape(row["success"].get<bool>() ? "grasped" : row.value("failure_reason", "")) << "</p>";
    world.reset(sim::sample_episode(seed));
    picture("seed" + std::to_string(seed), "start: " + row.value("placement", ""));
    int n = 0;
    for (const auto& m : row.value("moments", json::array())) {
      sim::JointVector q{};
      for (int i = 0; i < sim::kArmDof; ++i) q[i] = m["arm"][i].get<double>();
      const std::vector<double> b = m["box_pose"];  // x y z, then the quaternion x y z w
      const double position[3] = {b.at(0), b.at(1), b.at(2)};
      const double quaternion[4] = {b.at(6), b.at(3), b.at(4), b.at(5)};
      world.show(q, m["finger_width"].get<double>(), position, quaternion);
      char when[32];
      std::snprintf(when, sizeof when, " (%.1f s)", m["sim_time"].get<double>());
      picture("seed" + std::to_string(seed) + "_" + std::to_string(++n), m["label"].get<std::string>() + when);
    }
    h << "</div>";
  }
  fs::remove_all(o.out + "/frames");
  h << "<h2>Episodes</h2>" << episode_table(rows, o.out) << provenance_section(merged.provenance);
  h << "</body></html>\n";
  std::ofstream(o.out + "/index.html") << h.str();
  std::cout << "report: " << fs::absolute(o.out + "/index.html").string() << "\n";
}

}  // namespace

void add_report_commands(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* r = app.add_subcommand("report", "an HTML page from exg eval results files (shards are merged)");
  r->add_option("files", o->files, "results files (JSON lines); several are merged, a seed once")
      ->required()->check(CLI::ExistingFile);
  r->add_option("--out", o->out, "output folder")->capture_default_str();
  r->add_option("--frames", o->frames, "episodes shown as strips of pictures (the start, each push, the lift)")->capture_default_str();
  r->callback([o] { report(*o); });
}

}  // namespace exg::cli
