#include "saviour/report/report_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "saviour/dds/xml_escape.h"

namespace saviour::report {
namespace {

namespace fs = std::filesystem;

// Robot colours, in robot-id order; red is kept for victims.
constexpr const char* kRobotColours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
constexpr const char* kVictimColour = "#d62728";

std::string Number(double value, int decimals = 2) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// "robot1/3" -> "robot1_3": a victim id as a file name.
std::string FileStem(const std::string& id) {
  std::string out = id;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return out;
}

std::map<std::string, std::string> RobotColours(const MissionRecord& record) {
  std::map<std::string, std::string> colours;
  size_t next = 0;
  for (const auto& [id, robot] : record.robots) {
    colours[id] = kRobotColours[next++ % std::size(kRobotColours)];
  }
  return colours;
}

// One map panel: world metres to SVG pixels, y up.
class Panel {
 public:
  Panel(Vec2 lo, Vec2 hi, double scale, double left, double top)
      : lo_(lo), hi_(hi), scale_(scale), left_(left), top_(top) {}
  double X(double x) const { return left_ + (x - lo_.x()) * scale_; }
  double Y(double y) const { return top_ + (hi_.y() - y) * scale_; }
  double width() const { return (hi_.x() - lo_.x()) * scale_; }
  double height() const { return (hi_.y() - lo_.y()) * scale_; }

  void Line(std::ostream& out, const Vec2& a, const Vec2& b, const std::string& colour,
            double width, const std::string& extra = "") const {
    out << "<line x1=\"" << Number(X(a.x()), 1) << "\" y1=\"" << Number(Y(a.y()), 1) << "\" x2=\""
        << Number(X(b.x()), 1) << "\" y2=\"" << Number(Y(b.y()), 1) << "\" stroke=\"" << colour
        << "\" stroke-width=\"" << Number(width, 1) << "\"" << extra << "/>\n";
  }
  // Every `step`-th point, so long missions stay small files.
  void Path(std::ostream& out, const std::vector<TimedPose>& poses, const std::string& colour,
            const std::string& extra) const {
    if (poses.size() < 2) return;
    const size_t step = std::max<size_t>(1, poses.size() / 2000);
    out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\"" << extra
        << " points=\"";
    for (size_t i = 0; i < poses.size(); i += step) {
      if (!poses[i].position.allFinite()) continue;
      out << Number(X(poses[i].position.x()), 1) << "," << Number(Y(poses[i].position.y()), 1)
          << " ";
    }
    out << "\"/>\n";
  }
  void Circle(std::ostream& out, const Vec2& centre, double radius_px, const std::string& stroke,
              const std::string& fill) const {
    out << "<circle cx=\"" << Number(X(centre.x()), 1) << "\" cy=\"" << Number(Y(centre.y()), 1)
        << "\" r=\"" << Number(radius_px, 1) << "\" stroke=\"" << stroke << "\" fill=\"" << fill
        << "\" stroke-width=\"2\"/>\n";
  }
  void Label(std::ostream& out, const Vec2& at, const std::string& text, double dx = 8) const {
    out << "<text x=\"" << Number(X(at.x()) + dx, 1) << "\" y=\"" << Number(Y(at.y()) - 6, 1)
        << "\" font-size=\"11\">" << dds::EscapeXml(text) << "</text>\n";
  }

 private:
  Vec2 lo_, hi_;
  double scale_, left_, top_;
};

const char* SurfaceColour(simulator::SurfaceKind kind) {
  switch (kind) {
    case simulator::SurfaceKind::kWall:
      return "#222";
    case simulator::SurfaceKind::kObstacle:
      return "#666";
    case simulator::SurfaceKind::kDebris:
      return "#a0522d";
    case simulator::SurfaceKind::kDoor:
      return "#c8a000";
  }
  return "#222";
}

std::string Percent(double fraction) { return Number(100 * fraction, 1) + " %"; }

double Ratio(uint64_t part, uint64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0;
}

}  // namespace

std::string RenderMapSvg(const simulator::World& world, const MissionRecord& record,
                         const MissionScore& score) {
  simulator::Vec2 world_lo, world_hi;
  world.Bounds(&world_lo, &world_hi);
  const Vec2 lo(world_lo.x() - 0.5, world_lo.y() - 0.5), hi(world_hi.x() + 0.5, world_hi.y() + 0.5);
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double scale = std::clamp(520.0 / extent, 4.0, 60.0);  // px per m
  const double gap = 30, title = 24;
  const Panel truth(lo, hi, scale, 10, title + 10);
  const Panel merged(lo, hi, scale, 10 + truth.width() + gap, title + 10);
  const auto colours = RobotColours(record);
  const double width = 20 + 2 * truth.width() + gap, height = truth.height() + title + 60;

  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Number(width, 0) << "\" height=\""
      << Number(height, 0) << "\" viewBox=\"0 0 " << Number(width, 0) << " " << Number(height, 0)
      << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Panel* panel : {&truth, &merged}) {
    out << "<rect x=\"" << Number(panel->X(lo.x()), 1) << "\" y=\"" << Number(panel->Y(hi.y()), 1)
        << "\" width=\"" << Number(panel->width(), 1) << "\" height=\""
        << Number(panel->height(), 1) << "\" fill=\"#fafafa\" stroke=\"#ccc\"/>\n";
  }
  out << "<text x=\"10\" y=\"22\" font-size=\"15\">True map: walls, true paths, victims</text>\n";
  out << "<text x=\"" << Number(merged.X(lo.x()), 1) << "\" y=\"22\" font-size=\"15\">"
      << (record.map_from_station ? "Station's merged map" : "Robots' own maps (no station)")
      << ", SLAM paths, reported victims</text>\n";

  // Left: the truth.
  for (const simulator::WorldSegment& s : world.segments) {
    truth.Line(out, Vec2(s.segment.a.x(), s.segment.a.y()), Vec2(s.segment.b.x(), s.segment.b.y()),
               SurfaceColour(s.kind), 2.5);
  }
  for (const auto& [id, robot] : record.robots) {
    truth.Path(out, robot.truth, colours.at(id), "");
  }
  const std::vector<TrueVictim> victims = TrueVictims(record, world);
  for (const TrueVictim& v : victims) {
    truth.Circle(out, v.position, world.victim_scoring_radius_m * scale, kVictimColour, "none");
    truth.Label(out, v.position, v.id);
  }
  truth.Circle(out, Vec2(world.station_position.x(), world.station_position.y()), 5, "#000",
               "#000");
  truth.Label(out, Vec2(world.station_position.x(), world.station_position.y()), "station");

  // Right: what the robots and the station made of it.
  for (const TrueVictim& v : victims) {  // faint, for reference
    merged.Circle(out, v.position, world.victim_scoring_radius_m * scale, "#f3c0c0", "none");
  }
  for (const MapLine& line : record.map) {
    const auto colour = colours.find(line.robot_id);
    merged.Line(out, line.start, line.end, colour != colours.end() ? colour->second : "#222", 2);
  }
  for (const auto& [id, robot] : record.robots) {
    merged.Path(out, robot.estimate, colours.at(id), " stroke-dasharray=\"4 2\"");
  }
  for (const VictimScore& v : score.victims) {
    const std::string colour = v.true_positive ? "#2ca02c" : v.duplicate ? "#999" : "#ff7f0e";
    merged.Circle(out, v.position, 6, colour, colour);
    merged.Label(out, v.position, v.victim_id);
  }

  // Legend.
  double x = 10;
  const double y = height - 18;
  for (const auto& [id, colour] : colours) {
    out << "<rect x=\"" << Number(x, 0) << "\" y=\"" << Number(y - 9, 0)
        << "\" width=\"14\" height=\"4\" fill=\"" << colour << "\"/><text x=\"" << Number(x + 18, 0)
        << "\" y=\"" << Number(y - 4, 0) << "\" font-size=\"12\">" << dds::EscapeXml(id)
        << "</text>\n";
    x += 80;
  }
  out << "<text x=\"" << Number(x, 0) << "\" y=\"" << Number(y - 4, 0)
      << "\" font-size=\"12\">solid: true path, dashed: SLAM; red ring: victim scoring radius; "
         "dot: report (green found, orange false, grey duplicate)</text>\n";
  out << "</svg>\n";
  return out.str();
}

std::string RenderExploredSvg(const MissionScore& score) {
  const double width = 560, height = 300, left = 50, right = 20, top = 30, bottom = 40;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double t_max = 1;
  for (const auto& [t, fraction] : score.explored_fraction_over_time) t_max = std::max(t_max, t);
  // A round time axis: steps of 10, 30, 60, 120 or 300 s.
  double step = 10;
  for (double candidate : {10.0, 30.0, 60.0, 120.0, 300.0, 600.0}) {
    step = candidate;
    if (t_max / candidate <= 8) break;
  }
  t_max = std::ceil(t_max / step) * step;
  auto X = [&](double t) { return left + plot_w * t / t_max; };
  auto Y = [&](double fraction) { return top + plot_h * (1 - std::clamp(fraction, 0.0, 1.0)); };

  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << left << "\" y=\"18\" font-size=\"14\">Explored fraction of the "
      << Number(score.explorable_m2, 0) << " m² to explore</text>\n";
  for (int p = 0; p <= 100; p += 25) {
    const double y = Y(p / 100.0);
    out << "<line x1=\"" << left << "\" y1=\"" << Number(y, 1) << "\" x2=\"" << left + plot_w
        << "\" y2=\"" << Number(y, 1) << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\""
        << Number(y + 4, 1) << "\" text-anchor=\"end\">" << p << " %</text>\n";
  }
  for (double t = 0; t <= t_max + 1e-9; t += step) {
    out << "<line x1=\"" << Number(X(t), 1) << "\" y1=\"" << top + plot_h << "\" x2=\""
        << Number(X(t), 1) << "\" y2=\"" << top + plot_h + 4 << "\" stroke=\"#444\"/><text x=\""
        << Number(X(t), 1) << "\" y=\"" << top + plot_h + 16 << "\" text-anchor=\"middle\">"
        << Number(t, 0) << "</text>\n";
  }
  out << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 6
      << "\" text-anchor=\"middle\">simulated time (s)</text>\n";
  out << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
      << plot_h << "\" fill=\"none\" stroke=\"#444\"/>\n";
  if (!score.explored_fraction_over_time.empty()) {
    out << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
    const size_t n = score.explored_fraction_over_time.size();
    const size_t stride = std::max<size_t>(1, n / 1000);
    for (size_t i = 0; i < n; i += stride) {
      const auto& [t, fraction] = score.explored_fraction_over_time[i];
      out << Number(X(t), 1) << "," << Number(Y(fraction), 1) << " ";
    }
    const auto& [t, fraction] = score.explored_fraction_over_time.back();
    out << Number(X(t), 1) << "," << Number(Y(fraction), 1) << "\"/>\n";
  }
  out << "</svg>\n";
  return out.str();
}

nlohmann::json ReportJson(const ReportInputs& inputs) {
  nlohmann::json report = ToJson(*inputs.score);
  report["world"] = inputs.world->name;
  report["recording"] = inputs.recording;
  report["map"] = {{"segments", inputs.record->map.size()},
                   {"from_station", inputs.record->map_from_station}};
  report["radio"] = {{"flows", ToJson(inputs.record->flows)}, {"nodes", inputs.radio}};
  report["components"] = inputs.components.contains("components") ? inputs.components["components"]
                                                                  : nlohmann::json::array();
  nlohmann::json photos = nlohmann::json::object();
  for (const ReportedVictim& v : inputs.record->victims) {
    if (!v.jpeg.empty()) photos[v.victim_id] = "victims/" + FileStem(v.victim_id) + ".jpg";
  }
  report["victims"]["photos"] = photos;
  return report;
}

std::string SummaryText(const ReportInputs& inputs) {
  const MissionScore& score = *inputs.score;
  std::ostringstream out;
  out << "victims: " << score.victims_found << " of " << score.victims_total << " found, "
      << score.false_positives << " false";
  const auto seen = std::count_if(score.sightings.begin(), score.sightings.end(),
                                  [](const VictimSighting& v) { return v.in_view_s > 0; });
  if (!score.sightings.empty()) out << " (" << seen << " in a camera's view)";
  out << "; explored " << Number(score.explored_m2, 1) << " of " << Number(score.explorable_m2, 1)
      << " m² (" << Percent(score.explored_fraction) << ") in " << Number(score.duration_s, 0)
      << " s; collisions " << score.collisions << "; SLAM ATE";
  for (const RobotScore& r : score.robots)
    out << " " << r.id << " " << Number(r.ate_rmse_m) << " m";
  for (const TopicFlow& flow : inputs.record->flows) {
    if (flow.topic.find("/map_segments") == std::string::npos || flow.onboard == 0) continue;
    out << "; " << flow.topic << " delivered " << Percent(Ratio(flow.at_station, flow.onboard));
  }
  return out.str();
}

Status WriteReport(const std::string& directory, const ReportInputs& inputs) {
  if (inputs.world == nullptr || inputs.record == nullptr || inputs.score == nullptr) {
    return Status::Error("report inputs are incomplete");
  }
  std::error_code error;
  fs::create_directories(fs::path(directory) / "victims", error);
  if (error) return Status::Error("cannot create " + directory + ": " + error.message());
  auto write = [&](const std::string& name, const std::string& content) -> Status {
    const fs::path path = fs::path(directory) / name;
    std::ofstream file(path, std::ios::binary);
    file << content;
    file.close();
    if (!file) return Status::Error("cannot write " + path.string());
    return Status();
  };
  const MissionRecord& record = *inputs.record;
  const MissionScore& score = *inputs.score;
  for (const ReportedVictim& v : record.victims) {
    if (v.jpeg.empty()) continue;
    if (Status s = write("victims/" + FileStem(v.victim_id) + ".jpg", v.jpeg); !s.ok()) return s;
  }
  if (Status s = write("map.svg", RenderMapSvg(*inputs.world, record, score)); !s.ok()) return s;
  if (Status s = write("explored.svg", RenderExploredSvg(score)); !s.ok()) return s;
  if (Status s = write("report.json", ReportJson(inputs).dump(2) + "\n"); !s.ok()) return s;

  std::ostringstream html;
  html << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>Saviour mission report: "
       << dds::EscapeXml(inputs.world->name)
       << "</title>\n<style>body{font-family:sans-serif;margin:2em;"
       << "max-width:1200px}table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px "
       << "solid #ccc;padding:3px 8px;text-align:right}th{background:#f0f0f0}td:first-child,"
       << "th:first-child{text-align:left}img.photo{height:96px}</style></head><body>\n";
  html << "<h1>Mission report: " << dds::EscapeXml(inputs.world->name) << "</h1>\n<p>"
       << dds::EscapeXml(SummaryText(inputs)) << "</p>\n<p>Recording: <code>"
       << dds::EscapeXml(inputs.recording)
       << "</code>; figures also in <a href=\"report.json\">report.json</a>.</p>\n";
  html << "<h2>Map</h2>\n<img src=\"map.svg\" alt=\"true and merged map\">\n";
  html << "<h2>Exploration</h2>\n<img src=\"explored.svg\" alt=\"explored fraction over time\">\n";

  html << "<h2>Robots</h2>\n<table><tr><th>robot</th><th>SLAM ATE (m)</th><th>max error (m)</th>"
       << "<th>final error (m)</th><th>poses judged</th><th>distance (m)</th><th>collisions</th>"
       << "</tr>\n";
  for (const RobotScore& r : score.robots) {
    html << "<tr><td>" << dds::EscapeXml(r.id) << "</td><td>" << Number(r.ate_rmse_m) << "</td><td>"
         << Number(r.max_error_m) << "</td><td>" << Number(r.final_error_m) << "</td><td>"
         << r.matched_poses << "</td><td>" << Number(r.distance_m, 1) << "</td><td>" << r.collisions
         << "</td></tr>\n";
  }
  html << "</table>\n<p>ATE: root-mean-square distance of each SLAM pose from the true pose at its"
       << " stamp, without alignment (every map starts at its robot's true start pose).</p>\n";

  html << "<h2>Victims</h2>\n<p>" << score.victims_found << " of " << score.victims_total
       << " found; " << score.true_positives << " true and " << score.false_positives
       << " false reports reached the station (scoring radius "
       << Number(inputs.world->victim_scoring_radius_m, 1) << " m).</p>\n";
  html << "<table><tr><th>report</th><th>robot</th><th>time (s)</th><th>position (m)</th>"
       << "<th>nearest victim</th>"
       << "<th>error (m)</th><th>verdict</th><th>detector</th><th>photo</th></tr>\n";
  for (const VictimScore& v : score.victims) {
    const auto report =
        std::find_if(record.victims.begin(), record.victims.end(),
                     [&](const ReportedVictim& r) { return r.victim_id == v.victim_id; });
    html << "<tr><td>" << dds::EscapeXml(v.victim_id) << "</td><td>" << dds::EscapeXml(v.robot_id)
         << "</td><td>" << Number(v.time_s, 1) << "</td><td>(" << Number(v.position.x()) << ", "
         << Number(v.position.y()) << ")</td><td>" << dds::EscapeXml(v.nearest_true_id)
         << "</td><td>" << (std::isfinite(v.error_m) ? Number(v.error_m) : "-") << "</td><td>"
         << (v.true_positive ? "found"
             : v.duplicate   ? "duplicate"
                             : "false")
         << "</td><td>" << dds::EscapeXml(report != record.victims.end() ? report->detector : "")
         << "</td><td>";
    if (report != record.victims.end() && !report->jpeg.empty()) {
      const std::string photo = "victims/" + FileStem(v.victim_id) + ".jpg";
      html << "<a href=\"" << photo << "\"><img class=\"photo\" src=\"" << photo << "\"></a>";
    }
    html << "</td></tr>\n";
  }
  html << "</table>\n";
  html << "<p>Every true victim, and when it was before a robot's camera: within "
       << Number(score.sighting_reach_m, 1)
       << " m of the robot (the detector's reach), whole in the image, no wall between (nor "
       << "rubble, for a lying victim); time summed over the robots. A victim seen and not "
       << "found is the detector's miss; one never seen, the exploration's.</p>\n"
       << "<table><tr><th>victim</th><th>posture</th><th>found</th><th>in view (s)</th>"
       << "<th>of that, facing the camera (s)</th><th>first in view (s)</th><th>by</th>"
       << "<th>nearest (m)</th></tr>\n";
  for (const VictimSighting& v : score.sightings) {
    const bool seen = v.in_view_s > 0;
    html << "<tr><td>" << dds::EscapeXml(v.true_id) << "</td><td>" << v.posture << "</td><td>"
         << (v.found ? "yes" : "no") << "</td><td>" << Number(v.in_view_s, 1) << "</td><td>"
         << (v.posture == "lying" ? "-" : Number(v.facing_view_s, 1)) << "</td><td>"
         << (seen ? Number(v.first_in_view_s, 1) : "-") << "</td><td>"
         << dds::EscapeXml(v.first_seen_by) << "</td><td>"
         << (seen ? Number(v.nearest_view_m) : "-") << "</td></tr>\n";
  }
  html << "</table>\n";

  html << "<h2>Radio</h2>\n<table><tr><th>topic</th><th>sent onboard</th><th>at the station</th>"
       << "<th>ratio</th></tr>\n";
  for (const TopicFlow& flow : record.flows) {
    const bool distinct = flow.distinct_onboard > 0;
    const uint64_t sent = distinct ? flow.distinct_onboard : flow.onboard;
    const uint64_t heard = distinct ? flow.distinct_at_station : flow.at_station;
    html << "<tr><td>" << dds::EscapeXml(flow.topic) << (distinct ? " (distinct)" : "")
         << "</td><td>" << sent << "</td><td>" << heard << "</td><td>"
         << Percent(Ratio(heard, sent)) << "</td></tr>\n";
  }
  html << "</table>\n<p>Poses and status cross the air at a lower rate than they are published "
       << "(docs/TOPICS.md), so their ratio is the air rate, not a loss; map segments and victim "
       << "reports are delivered reliably.</p>\n";
  if (!inputs.radio.empty()) {
    html << "<table><tr><th>node</th><th>frames sent</th><th>data kB</th><th>control kB</th>"
         << "<th>retransmissions</th><th>lost on the link</th><th>relayed for others</th>"
         << "<th>delivered</th><th>unacknowledged</th></tr>\n";
    for (const nlohmann::json& node : inputs.radio) {
      auto count = [&](const char* key) { return node.value(key, uint64_t{0}); };
      html << "<tr><td>" << dds::EscapeXml(node.value("id", std::string("?"))) << "</td><td>"
           << count("frames_sent") << "</td><td>"
           << Number(static_cast<double>(count("data_bytes_sent")) / 1000, 1) << "</td><td>"
           << Number(static_cast<double>(count("control_bytes_sent")) / 1000, 1) << "</td><td>"
           << count("retransmissions") << "</td><td>" << count("dropped_by_link") << "</td><td>"
           << count("forwarded") << "</td><td>" << count("delivered") << "</td><td>"
           << count("unacknowledged") << "</td></tr>\n";
    }
    html << "</table>\n";
  }

  const nlohmann::json components = inputs.components.contains("components")
                                        ? inputs.components["components"]
                                        : nlohmann::json::array();
  if (!components.empty()) {
    html << "<h2>Components</h2>\n<table><tr><th>component</th><th>exit code</th><th>run (s)</th>"
         << "<th>CPU (s)</th><th>CPU (%)</th><th>peak memory (MB)</th></tr>\n";
    for (const nlohmann::json& c : components) {
      html << "<tr><td>" << dds::EscapeXml(c.value("name", std::string("?"))) << "</td><td>"
           << c.value("exit_code", -1) << "</td><td>" << Number(c.value("run_s", 0.0), 1)
           << "</td><td>" << Number(c.value("cpu_s", 0.0), 1) << "</td><td>"
           << Number(c.value("cpu_percent", 0.0), 0) << "</td><td>"
           << Number(c.value("peak_rss_mb", 0.0), 0) << "</td></tr>\n";
    }
    html << "</table>\n";
  }
  html << "</body></html>\n";
  return write("index.html", html.str());
}

}  // namespace saviour::report
