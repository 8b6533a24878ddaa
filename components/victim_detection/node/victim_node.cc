#include "victim_node.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "conversion.h"

#ifndef SAVIOUR_SOURCE_DIR
#define SAVIOUR_SOURCE_DIR "."
#endif
#ifndef SAVIOUR_HAARCASCADES_DIR
#define SAVIOUR_HAARCASCADES_DIR "/usr/share/opencv4/haarcascades"
#endif

namespace saviour::victims {

Status ApplyParameters(const dds::Parameters& parameters, VictimNodeOptions* o) {
  std::map<std::string, double*> doubles = {
      {"camera.horizontal_fov_rad", &o->horizontal_fov_rad},
      {"camera.height_m", &o->camera_height_m},
      {"camera.mount_forward_m", &o->camera_forward_m},
      {"laser.mount_forward_m", &o->laser_forward_m},
      {"max_pose_gap_s", &o->max_pose_gap_s},
      {"detector.upright_threshold", &o->detector.upright_threshold},
      {"detector.lying_threshold", &o->detector.lying_threshold},
      {"detector.min_confidence", &o->detector.combiner.min_confidence},
      {"detector.hog_scale", &o->detector.hog_scale},
      {"tracker.gate_m", &o->tracker.gate_m},
      {"tracker.probable_confidence", &o->tracker.probable_confidence},
      {"tracker.definite_confidence", &o->tracker.definite_confidence},
      {"tracker.candidate_timeout_s", &o->tracker.candidate_timeout_s},
      {"tracker.republish_shift_m", &o->tracker.republish_shift_m},
      {"localisation.max_range_m", &o->localisation.max_range_m},
      {"cue_range_m", &o->cue_range_m},
  };
  std::map<std::string, int*> ints = {{"tracker.probable_hits", &o->tracker.probable_hits},
                                      {"tracker.definite_hits", &o->tracker.definite_hits},
                                      {"detector.hog_stride_px", &o->detector.hog_stride_px},
                                      {"jpeg_quality", &o->jpeg_quality},
                                      {"max_waiting_images", &o->max_waiting_images}};
  std::map<std::string, bool*> bools = {{"detector.skin_gating", &o->detector.skin_gating},
                                        {"detector.stock_faces", &o->detector.stock_faces},
                                        {"detector.stock_bodies", &o->detector.stock_bodies}};
  for (const auto& [name, value] : parameters.values()) {
    (void)value;
    if (auto d = doubles.find(name); d != doubles.end()) {
      auto v = parameters.Get<double>(name, *d->second);
      if (!v.ok()) return v.status();
      if (!std::isfinite(v.value())) return Status::Error("parameter '" + name + "': not finite");
      *d->second = v.value();
    } else if (auto i = ints.find(name); i != ints.end()) {
      auto v = parameters.Get<int>(name, *i->second);
      if (!v.ok()) return v.status();
      *i->second = v.value();
    } else if (auto b = bools.find(name); b != bools.end()) {
      auto v = parameters.Get<bool>(name, *b->second);
      if (!v.ok()) return v.status();
      *b->second = v.value();
    } else {
      return Status::Error("unknown parameter '" + name +
                           "' (see components/victim_detection/README.md)");
    }
  }
  if (!(o->horizontal_fov_rad > 0.1 && o->horizontal_fov_rad < 3.0)) {
    return Status::Error("camera.horizontal_fov_rad must be in (0.1, 3.0)");
  }
  if (!(o->detector.hog_scale >= 1.01 && o->detector.hog_scale <= 2) ||
      o->detector.hog_stride_px < 4 || o->detector.hog_stride_px % 4 != 0) {
    return Status::Error("need 1.01 <= detector.hog_scale <= 2, detector.hog_stride_px 4, 8, ...");
  }
  if (o->max_waiting_images < 0) return Status::Error("max_waiting_images must be >= 0");
  if (!(o->cue_range_m >= 0 && std::isfinite(o->cue_range_m))) {
    return Status::Error("cue_range_m must be a finite number >= 0 (0: no cues)");
  }
  if (o->tracker.probable_hits < 1 || o->tracker.definite_hits < o->tracker.probable_hits) {
    return Status::Error("need 1 <= tracker.probable_hits <= tracker.definite_hits");
  }
  return Status();
}

VictimNode::VictimNode(const VictimNodeOptions& options)
    : options_(options), tracker_(options.robot, options.tracker) {}

Result<std::unique_ptr<VictimNode>> VictimNode::Create(const VictimNodeOptions& options) {
  std::unique_ptr<VictimNode> n(new VictimNode(options));
  if (Status s = n->Init(); !s.ok()) return s;
  return n;
}

Status VictimNode::Init() {
  auto detector = VictimDetector::Create(options_.detector, options_.models_dir, options_.haar_dir,
                                         options_.lbp_dir);
  if (!detector.ok()) return detector.status();
  detector_ = std::move(detector).value();
  dds::NodeOptions node_options = options_.node;
  node_options.name = "victim_detection";
  node_options.namespace_ = "/" + options_.robot;
  auto node = dds::Node::Create(node_options);
  if (!node.ok()) return node.status();
  node_ = std::move(node).value();
  const std::string prefix = "/" + options_.robot;
  auto publisher =
      node_->CreatePublisher<saviour_msgs::msg::VictimReport>(prefix + "/victims", "events");
  if (!publisher.ok()) return publisher.status();
  reports_publisher_ = publisher.value();
  auto cues = node_->CreatePublisher<saviour_msgs::msg::VictimReport>(prefix + "/victim_cues",
                                                                      "sensor_data");
  if (!cues.ok()) return cues.status();
  cues_publisher_ = cues.value();
  auto image = node_->CreateSubscription<sensor_msgs::msg::Image>(
      prefix + "/camera/image", "sensor_data",
      [this](const sensor_msgs::msg::Image& m, const dds::SampleInfo&) { OnImage(m); });
  if (!image.ok()) return image.status();
  subscriptions_.push_back(image.value());
  // The state profile keeps only the latest pose; while the detector works on an image, the
  // poses of the next images' times would be lost.
  auto state = node_->qos_profiles().Get("state");
  if (!state.ok()) return state.status();
  dds::QosProfile pose_history = state.value();
  pose_history.depth = 50;
  auto pose = node_->CreateSubscription<geometry_msgs::msg::PoseStamped>(
      prefix + "/pose", pose_history,
      [this](const geometry_msgs::msg::PoseStamped& m, const dds::SampleInfo&) { OnPose(m); });
  if (!pose.ok()) return pose.status();
  subscriptions_.push_back(pose.value());
  auto scan = node_->CreateSubscription<sensor_msgs::msg::LaserScan>(
      prefix + "/scan", "sensor_data",
      [this](const sensor_msgs::msg::LaserScan& m, const dds::SampleInfo&) { OnScan(m); });
  if (!scan.ok()) return scan.status();
  subscriptions_.push_back(scan.value());
  std::vector<std::string> foreign = {"/station/victims"};
  for (const auto& peer : options_.peers) foreign.push_back("/" + peer + "/victims");
  for (const auto& topic : foreign) {
    auto sub = node_->CreateSubscription<saviour_msgs::msg::VictimReport>(
        topic, "events", [this](const saviour_msgs::msg::VictimReport& m, const dds::SampleInfo&) {
          OnForeignReport(m);
        });
    if (!sub.ok()) return sub.status();
    subscriptions_.push_back(sub.value());
  }
  node_->logger().Info("detecting victims in {}/camera/image (skin gating {}), reporting on {}",
                       prefix, options_.detector.skin_gating ? "on" : "off", prefix + "/victims");
  return Status();
}

void VictimNode::OnPose(const geometry_msgs::msg::PoseStamped& msg) {
  auto pose = PoseFromMessage(msg);
  if (!pose.ok()) {
    node_->logger().Warn("{}/pose: {}; ignored", "/" + options_.robot, pose.status().message());
    return;
  }
  const int64_t stamp = StampNs(msg.header().stamp());
  if (!poses_.Add(stamp, pose.value())) {  // time went backwards
    images_without_pose_ += static_cast<int>(waiting_.size());
    waiting_.clear();
  }
  while (!waiting_.empty() && waiting_.front().stamp_ns <= stamp) {
    const StampedImage image = std::move(waiting_.front());
    waiting_.pop_front();
    Process(image);
  }
}

void VictimNode::OnScan(const sensor_msgs::msg::LaserScan& msg) {
  const int64_t stamp = StampNs(msg.header().stamp());
  if (!scans_.empty() && stamp < scans_.back().first) scans_.clear();
  scans_.push_back({stamp, ScanFromMessage(msg, options_.laser_forward_m)});
  while (scans_.size() > 20) scans_.pop_front();
}

const ScanView* VictimNode::ScanNearest(int64_t stamp) const {
  const ScanView* nearest = nullptr;
  int64_t best_gap = INT64_MAX;
  for (const auto& [t, scan] : scans_) {
    if (std::llabs(t - stamp) < best_gap) {
      best_gap = std::llabs(t - stamp);
      nearest = &scan;
    }
  }
  return nearest;
}

void VictimNode::OnForeignReport(const saviour_msgs::msg::VictimReport& report) {
  if (report.robot_id() == options_.robot) return;
  const double x = report.position().x(), y = report.position().y();
  if (!std::isfinite(x) || !std::isfinite(y) || report.victim_id().empty()) return;
  tracker_.AddForeignReport(report.victim_id(), {x, y}, report.confidence(),
                            StampNs(report.header().stamp()));
}

void VictimNode::OnImage(const sensor_msgs::msg::Image& msg) {
  ++images_;
  auto rgb = ImageToRgb(msg);
  if (!rgb.ok()) {
    ++rejected_images_;
    node_->logger().Warn("camera image rejected: {}", rgb.status().message());
    return;
  }
  StampedImage image{StampNs(msg.header().stamp()), std::move(rgb).value()};
  if (!poses_.newest_stamp() || *poses_.newest_stamp() < image.stamp_ns) {
    // Its pose is still on its way: SLAM runs behind the camera, by more than an image
    // period on a loaded machine. Beyond options_.max_waiting_images the oldest goes ahead
    // with the poses there are.
    waiting_.push_back(std::move(image));
    if (static_cast<int>(waiting_.size()) > options_.max_waiting_images) {
      const StampedImage oldest = std::move(waiting_.front());
      waiting_.pop_front();
      Process(oldest);
    }
    return;
  }
  Process(image);
}

void VictimNode::Process(const StampedImage& stamped) {
  const std::optional<Pose2D> pose =
      poses_.At(stamped.stamp_ns, static_cast<int64_t>(options_.max_pose_gap_s * 1e9));
  if (!pose) {
    ++images_without_pose_;
    node_->logger().Debug("no pose within {} s of the image; skipped", options_.max_pose_gap_s);
    return;
  }
  const int64_t stamp = stamped.stamp_ns;
  const cv::Mat& image = stamped.rgb;
  auto detections = detector_->Detect(image);
  if (!detections.ok()) {
    ++rejected_images_;
    node_->logger().Warn("camera image rejected: {}", detections.status().message());
    return;
  }
  const CameraModel camera =
      CameraModel::FromHorizontalFov(image.cols, image.rows, options_.horizontal_fov_rad,
                                     options_.camera_height_m, options_.camera_forward_m);
  LocalisationOptions localisation = options_.localisation;
  localisation.max_range_m = std::max(localisation.max_range_m, options_.cue_range_m);
  std::vector<Observation> observations;
  for (const auto& h : detections.value().victims) {
    auto fix = Localise(camera, h, *pose, ScanNearest(stamp), localisation);
    if (!fix.ok()) continue;
    Observation observation{fix.value().map, h.confidence, h.evidence, fix.value().range_m,
                            h.Summary()};
    if (observation.range_m <= options_.localisation.max_range_m) {
      observations.push_back(std::move(observation));
    } else if (Status s = cues_publisher_->Publish(ToVictimCue(observation, options_.robot, stamp));
               s.ok()) {
      ++cues_;
    } else {
      node_->logger().Error("cannot publish victim cue: {}", s.message());
    }
  }
  for (size_t index : tracker_.AddFrame(observations, stamp)) {
    const TrackedVictim& v = tracker_.victims()[index];
    const auto report = ToVictimReport(v, options_.robot, stamp, image, options_.jpeg_quality);
    if (Status s = reports_publisher_->Publish(report); !s.ok()) {
      node_->logger().Error("cannot publish victim report: {}", s.message());
      continue;
    }
    tracker_.MarkReported(index);
    ++reports_;
    node_->logger().Info("victim {} at ({:.2f}, {:.2f}) confidence {:.2f}: {}", v.id, v.position.x,
                         v.position.y, v.confidence, report.detector());
  }
}

namespace {

struct CommandLine {
  std::string robot = "robot1";
  std::string models = std::string(SAVIOUR_SOURCE_DIR) + "/components/victim_detection/models";
  std::string haar = SAVIOUR_HAARCASCADES_DIR;
  std::string peers;
  bool skin_gating = DetectorOptions().skin_gating;
};
CommandLine& Line() {
  static CommandLine line;
  return line;
}

}  // namespace

void add_node_options(CLI::App* app) {
  CommandLine& c = Line();
  app->add_option("--robot", c.robot, "Robot id: topics /<robot>/...")->capture_default_str();
  app->add_option("--models", c.models, "Folder of the trained models")->capture_default_str();
  app->add_option("--haar-dir", c.haar, "opencv-data Haar cascades")->capture_default_str();
  app->add_option("--peers", c.peers, "Other robots whose reports to fuse, comma-separated");
  app->add_flag("--skin-gating,!--no-skin-gating", c.skin_gating,
                "Trained detectors look only near skin (faster, misses victims showing none)");
  app->footer(
      "Node arguments: --domain D --use-sim-time --dds VENDOR --qos-file F --params-file F\n"
      "-p name:=value --log-level L. Parameters: components/victim_detection/README.md.");
}

int RunVictimNode(const std::vector<std::string>& remaining) {
  const CommandLine& c = Line();
  dds::NodeOptions defaults;
  defaults.name = "victim_detection";
  auto node_options = dds::ParseNodeArguments(remaining, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  VictimNodeOptions options;
  options.robot = c.robot;
  options.models_dir = c.models;
  options.haar_dir = c.haar;
  options.lbp_dir = (std::filesystem::path(c.haar).parent_path() / "lbpcascades").string();
  options.detector.skin_gating = c.skin_gating;
  std::stringstream peers(c.peers);
  for (std::string peer; std::getline(peers, peer, ',');) {
    if (!peer.empty()) options.peers.push_back(peer);
  }
  if (Status s = ApplyParameters(node_options.value().parameters, &options); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return 2;
  }
  options.node = std::move(node_options).value();
  auto node = VictimNode::Create(options);
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::printf("victim detection for %s on domain %d\n", options.robot.c_str(),
              node.value()->node().domain_id());
  std::fflush(stdout);
  node.value()->node().executor().Spin();
  std::printf("%d images, %d rejected, %d without a pose, %d reports, %d cues\n",
              node.value()->images(), node.value()->rejected_images(),
              node.value()->images_without_pose(), node.value()->reports(), node.value()->cues());
  return 0;
}

}  // namespace saviour::victims
