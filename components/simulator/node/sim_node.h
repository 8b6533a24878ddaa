// SimNode: puts a Simulation on DDS. One dds::Node per domain — the station's and one onboard
// domain per robot — all spun by one executor on the thread that calls Run(), which also steps
// the simulation, so no locks are needed. Paced to a real-time factor, or as fast as possible.
#ifndef SAVIOUR_SIMULATOR_NODE_SIM_NODE_H_
#define SAVIOUR_SIMULATOR_NODE_SIM_NODE_H_

#include <memory>
#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/simulator/simulation.h"

namespace saviour::simulator {

struct SimNodeOptions {
  int domain_base = 0;            // the station's domain; robot k (1-based) gets domain_base + k
  double real_time_factor = 1.0;  // simulated s per wall s; 0: as fast as possible
  double duration_s = 0;          // simulated seconds to run; 0: until SIGINT/SIGTERM
  int jpeg_quality = 80;          // CompressedImage
  dds::NodeOptions node;          // backend, QoS file, log level; name and domain are set per node
};

class SimNode : public SimulationListener {
 public:
  // Creates the nodes, publishers and cmd_vel subscriptions; fails if DDS does.
  static Result<std::unique_ptr<SimNode>> Create(std::unique_ptr<Simulation> simulation,
                                                 const SimNodeOptions& options);

  // Steps the simulation until duration_s or a signal. Returns the wall time it took, in s.
  double Run();

  int RobotDomain(int robot) const { return options_.domain_base + robot + 1; }
  const Simulation& simulation() const { return *simulation_; }

  void OnClock(int64_t time_ns) override;
  void OnScan(int robot, int64_t stamp_ns, const std::vector<float>& ranges_m) override;
  void OnOdometry(int robot, int64_t stamp_ns, const Odometry& odometry) override;
  void OnBattery(int robot, int64_t stamp_ns, const Battery& battery) override;
  void OnImage(int robot, int64_t stamp_ns, const RgbImage& image, bool raw,
               bool compressed) override;
  void OnRadio(int64_t stamp_ns, const std::vector<float>& signal_dbm,
               const std::vector<float>& delivery_ratio) override;
  void OnGroundTruth(int64_t stamp_ns) override;
  void OnContact(int robot, int64_t stamp_ns) override;

 private:
  struct Domain {
    std::unique_ptr<dds::Node> node;
    std::shared_ptr<dds::Publisher<rosgraph_msgs::msg::Clock>> clock;
    std::shared_ptr<dds::Publisher<saviour_msgs::msg::SignalMatrix>> signal_matrix;
  };
  struct RobotIo {
    std::shared_ptr<dds::Publisher<sensor_msgs::msg::LaserScan>> scan;
    std::shared_ptr<dds::Publisher<nav_msgs::msg::Odometry>> odom;
    std::shared_ptr<dds::Publisher<sensor_msgs::msg::BatteryState>> battery;
    std::shared_ptr<dds::Publisher<sensor_msgs::msg::Image>> image;
    std::shared_ptr<dds::Publisher<sensor_msgs::msg::CompressedImage>> compressed;
    std::shared_ptr<dds::Subscription<geometry_msgs::msg::Twist>> cmd_vel;
    std::shared_ptr<dds::Subscription<saviour_msgs::msg::VictimReport>> victims;  // station's
    sensor_msgs::msg::LaserScan scan_message;  // reused between scans
  };

  SimNode(std::unique_ptr<Simulation> simulation, const SimNodeOptions& options)
      : simulation_(std::move(simulation)), options_(options) {}
  Status Init();
  void Report(const Status& status, const char* what) const;

  std::unique_ptr<Simulation> simulation_;
  SimNodeOptions options_;
  dds::Executor executor_;
  std::vector<Domain> domains_;  // [0]: station, [k + 1]: robot k
  std::vector<RobotIo> robots_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::GroundTruth>> ground_truth_;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_NODE_SIM_NODE_H_
