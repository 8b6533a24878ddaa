// The potential field of the paper's section 3: seven forces on the robot, summed.
//
//  1 walls      every map segment and live obstacle within rho0 repels,
//               F = k (1/rho - 1/rho0) / rho^2 * (q - q_obs)/rho, times near_gain inside
//               near_distance ("much stronger within a threshold"); rho is measured from the
//               robot's disc, not its centre
//  2 goal       F = -k_att (q - q_goal), its magnitude capped so a far goal does not drown
//               the walls
//  3 robots     teammates repel like walls, with their own gains
//  4 uncleared  traversable cells the camera has not yet looked at attract (coverage_grid.h)
//  5 victims    probable and definite victims attract like the goal
//  6 repellers  the permanent repellers dropped every 15 s (navigator.h) repel like walls
//  7 access     a weak radio link pulls towards the neighbour heard best, never more than
//               k_access, so it keeps the team connected without forbidding exploration
//
// Beyond the paper: the rotational field (an obstacle beside the direction of travel repels
// less than one ahead: rotational_reduction), for smoother wall following. Pure functions.
#ifndef SAVIOUR_NAVIGATION_POTENTIAL_FIELD_H_
#define SAVIOUR_NAVIGATION_POTENTIAL_FIELD_H_

#include <limits>
#include <optional>
#include <vector>

#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct RepulsionOptions {
  double gain = 0.5;         // k_rep
  double influence_m = 1.2;  // rho0: no force beyond it
  double near_distance_m = 0.35;
  double near_gain = 4.0;  // multiplies the force inside near_distance_m
  double max_force = std::numeric_limits<double>::infinity();  // cap on |F| per source
};

struct PotentialFieldOptions {
  double robot_radius_m = 0.3;
  RepulsionOptions walls;
  RepulsionOptions robots{0.8, 2.0, 0.8, 3.0};
  // Capped: a repeller is dropped where the robot stands, so without a cap the next updates
  // see it at the clearance floor (rho = min_distance_m) and it swamps every other force
  // (measured: |F| ~ 18000 for a few seconds after each drop, the robot thrown about).
  // 2.0 from the benchmark (components/navigation/README.md): 0.6 lost the U-trap escape.
  RepulsionOptions repellers{0.15, 1.5, 0.5, 1.0, 2.0};
  double goal_gain = 1.0;       // k_att, 1/s
  double goal_max_force = 1.0;  // cap on |F_att|
  double victim_gain = 1.0;
  double victim_max_force = 1.0;
  double uncleared_gain = 0.8;   // |F| when uncleared cells surround the robot on one side
  double access_gain = 0.6;      // |F| at the link cutoff
  double access_weak_dbm = -82;  // the accessibility force starts below this
  double access_cutoff_dbm = -93;
  // 0 = the paper's plain field; 1 = an obstacle exactly beside the heading does not repel.
  double rotational_reduction = 0.6;
  double min_distance_m = 0.02;  // clearance floor, keeps 1/rho finite at contact
  // Cap on the summed wall force (inf: the paper's plain sum). In a passage narrower than
  // about twice rho0 every sector ahead pushes back and the sum out-pushes any attraction;
  // with a cap the attraction can lead through and the safety layer keeps the clearance.
  double walls_max_total = std::numeric_limits<double>::infinity();
};

// A teammate or the station as heard over the radio.
struct Neighbour {
  Vec2 position = Vec2::Zero();
  double signal_dbm = -200;  // measured to it; below the cutoff = no link
};

struct FieldInputs {
  Pose2 pose;
  std::vector<Segment2> wall_segments;  // map frame, only the nearby ones matter
  std::vector<Vec2> obstacle_points;    // map frame: live scan, one per angular sector
  std::optional<Vec2> goal;
  std::vector<Vec2> teammates;
  Vec2 uncleared = Vec2::Zero();  // from CoverageGrid::Attraction, |.| <= 1
  std::vector<Vec2> victims;      // ones this robot should go to
  std::vector<Vec2> repellers;
  std::vector<Neighbour> neighbours;  // for accessibility
};

// Every force on its own, for the operator's view, and their sum.
struct ForceBreakdown {
  Vec2 walls = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  Vec2 robots = Vec2::Zero();
  Vec2 uncleared = Vec2::Zero();
  Vec2 victims = Vec2::Zero();
  Vec2 repellers = Vec2::Zero();
  Vec2 access = Vec2::Zero();
  Vec2 Total() const { return walls + goal + robots + uncleared + victims + repellers + access; }
};

ForceBreakdown ComputeForces(const FieldInputs& inputs, const PotentialFieldOptions& options);

// The paper's equation (2) for one obstacle at `obstacle`, seen from a robot at `pose`.
Vec2 RepulsiveForce(const Pose2& pose, const Vec2& obstacle, const RepulsionOptions& repulsion,
                    const PotentialFieldOptions& options);
// The paper's equation (1) towards `target`, capped at `max_force`.
Vec2 AttractiveForce(const Vec2& position, const Vec2& target, double gain, double max_force);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_POTENTIAL_FIELD_H_
