#include "saviour/navigation/navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace saviour::navigation {
namespace {

// A scan taken at `stamp_s` with every beam at `range` (no return when range >= 20).
void Scan(Navigator* navigator, float range, double stamp_s = 0, int beams = 181) {
  navigator->SetScan(-M_PI / 2, M_PI / (beams - 1), std::vector<float>(beams, range), 20.0,
                     stamp_s);
}

Order OrderOf(Order::Kind kind) {
  Order order;
  order.kind = kind;
  return order;
}

Order GoalOrder(const Vec2& goal) {
  Order order = OrderOf(Order::Kind::kGoal);
  order.goal = goal;
  return order;
}

// A wall seen in one scan is a wall here (static_after_scans 0), unless a test says otherwise.
NavigatorOptions Options(Mode initial = Mode::kExplore) {
  NavigatorOptions options;
  options.initial_mode = initial;
  options.static_after_scans = 0;
  return options;
}

TEST(NavigatorTest, DrivesTowardsAnOperatorGoalAndStopsThere) {
  Navigator navigator(Options(Mode::kIdle));
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 25);
  navigator.HandleOrder(GoalOrder(Vec2(5, 0)));
  NavigationOutput out = navigator.Update(0);
  EXPECT_EQ(out.mode, Mode::kGoal);
  EXPECT_GT(out.linear_mps, 0.3);
  EXPECT_NEAR(out.angular_rps, 0, 1e-9);
  EXPECT_GT(out.forces.goal.x(), 0);
  // A goal to the left turns the robot first.
  navigator.HandleOrder(GoalOrder(Vec2(0, 5)));
  out = navigator.Update(0.1);
  EXPECT_GT(out.angular_rps, 0);
  EXPECT_LT(out.linear_mps, 0.05);
  // Arrived: idle, no motion.
  navigator.SetPose(Pose2{Vec2(0, 4.9), M_PI / 2}, 1);
  out = navigator.Update(1);
  EXPECT_EQ(out.mode, Mode::kIdle);
  EXPECT_EQ(out.linear_mps, 0);
}

TEST(NavigatorTest, FollowsAPathWaypointByWaypoint) {
  Navigator navigator(Options(Mode::kIdle));
  Scan(&navigator, 25);
  Order order;
  order.kind = Order::Kind::kPath;
  order.path = {Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)};
  navigator.HandleOrder(order);
  const std::vector<std::pair<Vec2, Vec2>> legs = {
      {Vec2(0, 0), Vec2(2, 0)}, {Vec2(1.9, 0), Vec2(2, 2)}, {Vec2(2, 1.9), Vec2(0, 2)}};
  double t = 0;
  for (const auto& [at, towards] : legs) {
    navigator.SetPose(Pose2{at, 0}, t);
    const NavigationOutput out = navigator.Update(t);
    EXPECT_EQ(out.mode, Mode::kPath);
    EXPECT_GT(out.forces.goal.dot(towards - at), 0) << "leg towards " << towards.transpose();
    t += 1;
  }
  navigator.SetPose(Pose2{Vec2(0.1, 2), M_PI}, t);
  EXPECT_EQ(navigator.Update(t).mode, Mode::kIdle);
}

TEST(NavigatorTest, TeleopObeysTheDeadManTimeoutAndTheSafetyLayer) {
  Navigator navigator(Options(Mode::kIdle));
  navigator.SetPose(Pose2{}, 0);
  Scan(&navigator, 25);
  navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
  navigator.SetTeleop(0.4, 0.2, 0.0);
  NavigationOutput out = navigator.Update(0.3);
  EXPECT_EQ(out.mode, Mode::kTeleop);
  EXPECT_DOUBLE_EQ(out.linear_mps, 0.4);
  EXPECT_DOUBLE_EQ(out.angular_rps, 0.2);
  out = navigator.Update(0.6);  // 0.6 s without a teleop message
  EXPECT_EQ(out.linear_mps, 0);
  EXPECT_EQ(out.angular_rps, 0);
  // A wall 0.35 m ahead: the operator cannot drive into it.
  Scan(&navigator, 0.35);
  navigator.SetTeleop(0.4, 0, 1.0);
  out = navigator.Update(1.1);
  EXPECT_EQ(out.linear_mps, 0);
  EXPECT_TRUE(out.safety_limited);
}

// While a scan is on its way the robot drives on: the safety layer judges from where the
// commands given since have taken it, and with no scan for scan_timeout_s lets it only turn.
TEST(NavigatorTest, AnOlderScanStopsSoonerAndAStaleOneOnlyLetsTheRobotTurn) {
  Navigator navigator(Options(Mode::kIdle));
  navigator.SetPose(Pose2{}, 0);
  navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
  // Walls ahead, 0.22 m beyond the disc and its margin; known: the second scan of them.
  for (int i = 0; i < 2; ++i) Scan(&navigator, 0.6, 0.0);
  navigator.SetTeleop(0.4, 0.3, 0.0);
  EXPECT_DOUBLE_EQ(navigator.Update(0.0).linear_mps, 0.4);  // it can stop in time
  // 0.3 s old: it has driven 0.12 m on towards the walls, so about 0.32 m/s is the most it can
  // stop from.
  navigator.SetTeleop(0.4, 0.3, 0.3);
  const NavigationOutput older = navigator.Update(0.3);
  EXPECT_LT(older.linear_mps, 0.38);
  EXPECT_GT(older.linear_mps, 0.25);
  EXPECT_TRUE(older.safety_limited);
  // 0.6 s old: blind, it may turn on the spot and nothing else.
  navigator.SetTeleop(0.4, 0.3, 0.6);
  const NavigationOutput stale = navigator.Update(0.6);
  EXPECT_EQ(stale.linear_mps, 0);
  EXPECT_DOUBLE_EQ(stale.angular_rps, 0.3);
  EXPECT_TRUE(stale.safety_limited);
  // A new scan, and it drives again.
  Scan(&navigator, 0.6, 0.6);
  EXPECT_DOUBLE_EQ(navigator.Update(0.6).linear_mps, 0.4);
}

// A return 0.5 m away, 52 degrees to the left, is beside the corridor ahead. After 0.3 s
// turning left at 1.5 rad/s on commands given since the scan, it is in the way.
TEST(NavigatorTest, TheSafetyLayerJudgesFromWhereTheCommandsSinceTheScanTookTheRobot) {
  auto speed_ahead_after = [](double turn_rps) {
    NavigatorOptions options = Options(Mode::kIdle);
    // One return: more beams cross its cell than end in it, so the grid never holds it
    // occupied and it may be something that moves. Here it stands still.
    options.safety.moving_obstacle_speed_mps = 0;
    Navigator navigator(options);
    navigator.SetPose(Pose2{}, 0);
    navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
    std::vector<float> ranges(181, 25.0f);
    ranges[90 + 52] = 0.5f;
    navigator.SetScan(-M_PI / 2, M_PI / 180, ranges, 20.0, 0.0);
    for (double t : {0.0, 0.1, 0.2}) {
      navigator.SetTeleop(0.0, turn_rps, t);
      navigator.Update(t);
    }
    navigator.SetTeleop(0.6, 0.0, 0.3);
    return navigator.Update(0.3).linear_mps;
  };
  EXPECT_DOUBLE_EQ(speed_ahead_after(0.0), 0.6);
  EXPECT_LT(speed_ahead_after(1.5), 0.45);
}

// The base sheds speed at 1 m/s^2: told to stop after driving at 0.6 m/s, it rolls on
// (0.135 m in 0.3 s), so the walls ahead are nearer than the last scan showed.
TEST(NavigatorTest, TheBaseRollsOnAfterAStopAndTheSafetyLayerKnowsIt) {
  Navigator navigator(Options(Mode::kIdle));
  navigator.SetPose(Pose2{}, 0);
  navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
  for (int i = 0; i < 2; ++i) Scan(&navigator, 0.75, 0.0);  // walls 0.75 m all round, known
  for (double t : {-0.2, -0.1}) {
    navigator.SetTeleop(0.6, 0.0, t);
    navigator.Update(t);
  }
  navigator.SetTeleop(0.0, 0.0, 0.0);
  navigator.Update(0.0);
  navigator.SetTeleop(0.6, 0.0, 0.3);
  const double allowed = navigator.Update(0.3).linear_mps;
  SafetyOptions safety;
  EXPECT_LT(allowed, LimitSpeed(0.6, 0, {Vec2(0.75, 0)}, safety) - 0.05);  // as if stopped
  EXPECT_NEAR(allowed, LimitSpeed(0.6, 0, {Vec2(0.75 - 0.135, 0)}, safety), 0.02);
}

// Something 0.8 m away on floor the robot had seen clear has moved in, and may be a teammate
// closing in: the robot keeps the room it may come closer while the robot brakes
// (LimitSpeedAmongMoving). The same returns from the start are a wall: its own braking
// distance is enough.
TEST(NavigatorTest, WhatMovedInOnClearFloorMayComeCloser) {
  auto speed_after = [](float first_range) {
    Navigator navigator(Options(Mode::kIdle));
    navigator.SetPose(Pose2{}, 0);
    navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
    for (int i = 0; i < 5; ++i) Scan(&navigator, first_range, 0.0);
    Scan(&navigator, 0.8f, 0.0);
    navigator.SetTeleop(0.6, 0.0, 0.0);
    return navigator.Update(0.0).linear_mps;
  };
  const double wall = speed_after(0.8f), moved_in = speed_after(4.0f);
  EXPECT_DOUBLE_EQ(wall, 0.6);
  std::vector<Vec2> ring;  // what the scan shows: 0.8 m from -90 to 90 degrees
  for (int i = 0; i < 181; ++i) {
    const double angle = -M_PI / 2 + M_PI * i / 180;
    ring.emplace_back(0.8 * std::cos(angle), 0.8 * std::sin(angle));
  }
  EXPECT_NEAR(moved_in, LimitSpeedAmongMoving(0.6, 0.0, ring, SafetyOptions{}, 0.0), 1e-3);
  EXPECT_LT(moved_in, 0.5);
  EXPECT_GT(moved_in, 0.1);
}

// What closes in marks the cells it leaves behind, so a return next to an occupied cell is
// not yet a wall: only one that has stood there for static_after_scans scans. A teammate
// creeping in at 3 cm a scan is braked for as moving the whole way; the wall it stops at,
// after those scans, is a wall.
TEST(NavigatorTest, WhatCreepsInIsMovingUntilItHasStoodForStaticAfterScans) {
  NavigatorOptions options = Options(Mode::kIdle);
  options.static_after_scans = 10;
  Navigator navigator(options);
  navigator.SetPose(Pose2{}, 0);
  navigator.HandleOrder(OrderOf(Order::Kind::kTeleop));
  auto speed_after_scan_at = [&](float range) {
    Scan(&navigator, range, 0.0);
    navigator.SetTeleop(0.6, 0.0, 0.0);
    return navigator.Update(0.0).linear_mps;
  };
  for (int i = 0; i < 10; ++i) {
    const float range = 1.05f - 0.03f * static_cast<float>(i);  // 1.05 m .. 0.78 m
    EXPECT_LT(speed_after_scan_at(range), 0.6) << range;
  }
  for (int i = 0; i < 10; ++i) speed_after_scan_at(0.78f);
  EXPECT_DOUBLE_EQ(speed_after_scan_at(0.78f), 0.6);
}

TEST(NavigatorTest, StopAndResumeReturnToThePreviousMode) {
  Navigator navigator(Options(Mode::kExplore));
  navigator.SetPose(Pose2{}, 0);
  Scan(&navigator, 5);
  navigator.HandleOrder(OrderOf(Order::Kind::kStop));
  NavigationOutput out = navigator.Update(0);
  EXPECT_EQ(out.mode, Mode::kEmergencyStop);
  EXPECT_EQ(out.linear_mps, 0);
  EXPECT_EQ(out.angular_rps, 0);
  navigator.HandleOrder(OrderOf(Order::Kind::kResume));
  EXPECT_EQ(navigator.Update(0.1).mode, Mode::kExplore);
  Order idle;
  idle.kind = Order::Kind::kMode;
  idle.mode = Mode::kIdle;
  navigator.HandleOrder(idle);
  EXPECT_EQ(navigator.Update(0.2).mode, Mode::kIdle);
}

TEST(NavigatorTest, DropsAPermanentRepellerEveryFifteenSeconds) {
  Navigator navigator(Options(Mode::kExplore));
  Scan(&navigator, 25);
  int dropped = 0;
  for (int step = 0; step <= 460; ++step) {  // 46 s at 10 Hz, moving steadily
    const double t = step * 0.1;
    navigator.SetPose(Pose2{Vec2(0.05 * step, 0), 0}, t);
    if (navigator.Update(t).new_repeller) ++dropped;
  }
  EXPECT_EQ(dropped, 3);  // at 15, 30 and 45 s
  ASSERT_EQ(navigator.repellers().size(), 3u);
  EXPECT_NEAR(navigator.repellers()[0].x(), 0.05 * 150, 1e-9);
}

TEST(NavigatorTest, StopsAndStaysAtAVictimUnlessATeammateIsAlreadyThere) {
  Navigator navigator(Options(Mode::kExplore));
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 25);
  navigator.SetVictim("robot2/1", Victim{Vec2(3, 0), 0.9});
  NavigationOutput out = navigator.Update(0);
  EXPECT_EQ(out.mode, Mode::kExplore);
  EXPECT_GT(out.forces.victims.x(), 0);
  navigator.SetPose(Pose2{Vec2(2.2, 0), 0}, 1);
  out = navigator.Update(1);
  EXPECT_EQ(out.mode, Mode::kStoppedAtVictim);
  EXPECT_EQ(out.linear_mps, 0);
  navigator.SetPose(Pose2{Vec2(2.2, 0), 0}, 30);
  EXPECT_EQ(navigator.Update(30).mode, Mode::kStoppedAtVictim);

  // Ordered to explore on, it leaves this victim: it neither stops it again nor pulls it
  // back, while another victim still attracts. An emergency stop and its resume return to
  // the victim.
  navigator.HandleOrder(Order{Order::Kind::kStop});
  navigator.HandleOrder(Order{Order::Kind::kResume});
  EXPECT_EQ(navigator.Update(31).mode, Mode::kStoppedAtVictim);
  Order explore{Order::Kind::kMode};
  explore.mode = Mode::kExplore;
  navigator.HandleOrder(explore);
  navigator.SetVictim("robot3/4", Victim{Vec2(3.4, 0.3), 0.9});  // the same one, re-reported
  navigator.SetVictim("robot2/2", Victim{Vec2(2.2, 6), 0.9});
  out = navigator.Update(32);
  EXPECT_EQ(out.mode, Mode::kExplore);
  EXPECT_GT(out.forces.victims.y(), 0);  // towards the other one only
  EXPECT_NEAR(out.forces.victims.x(), 0, 0.05 * out.forces.victims.norm());
  navigator.SetPose(Pose2{Vec2(2.6, 0.2), 0}, 33);
  EXPECT_EQ(navigator.Update(33).mode, Mode::kExplore);

  // With victim_stay_s it stays that long and then explores on, released from that victim.
  NavigatorOptions staying = Options(Mode::kExplore);
  staying.victim_stay_s = 20;
  Navigator leaving(staying);
  leaving.SetPose(Pose2{Vec2(2.2, 0), 0}, 0);
  Scan(&leaving, 25);
  leaving.SetVictim("robot2/1", Victim{Vec2(3, 0), 0.9});
  EXPECT_EQ(leaving.Update(1).mode, Mode::kStoppedAtVictim);
  EXPECT_EQ(leaving.Update(20.9).mode, Mode::kStoppedAtVictim);
  out = leaving.Update(21);
  EXPECT_EQ(out.mode, Mode::kExplore);
  EXPECT_EQ(out.forces.victims.norm(), 0);
  EXPECT_EQ(leaving.Update(22).mode, Mode::kExplore);

  // A victim a teammate already stands at neither attracts nor stops this robot; a weak
  // hypothesis neither.
  Navigator other(Options(Mode::kExplore));
  other.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&other, 25);
  other.SetTeammate("robot2", Vec2(3.5, 0), /*stopped_at_victim=*/true);
  other.SetVictim("robot2/1", Victim{Vec2(3, 0), 0.9});
  other.SetVictim("robot3/1", Victim{Vec2(0, 3), 0.2});
  out = other.Update(0);
  EXPECT_EQ(out.forces.victims, Vec2::Zero());
  other.SetPose(Pose2{Vec2(2.5, 0), 0}, 1);
  EXPECT_EQ(other.Update(1).mode, Mode::kExplore);
}

TEST(NavigatorTest, AVictimCueAttractsUntilItIsOldButNeverStopsTheRobot) {
  Navigator navigator(Options(Mode::kExplore));
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 25);
  EXPECT_GT(navigator.Update(0).forces.uncleared.norm(), 0);  // exploring
  navigator.SetVictimCue(Vec2(0, 4), 0);
  NavigationOutput out = navigator.Update(0);
  EXPECT_GT(out.forces.victims.y(), 0);
  EXPECT_NEAR(out.forces.victims.x(), 0, 1e-12);
  EXPECT_EQ(out.forces.uncleared, Vec2::Zero());  // it looks rather than explores on
  // Seen again 0.5 m on: the newer sighting replaces the old one.
  navigator.SetVictimCue(Vec2(0.5, 4), 1);
  out = navigator.Update(1);
  EXPECT_GT(out.forces.victims.x(), 0);
  // At the cue, the robot does not stop: only a report can do that.
  navigator.SetPose(Pose2{Vec2(0.5, 3.8), 0}, 2);
  EXPECT_EQ(navigator.Update(2).mode, Mode::kExplore);
  // Not seen for longer than victim_cue_timeout_s (3 s): it no longer attracts.
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 4.5);
  out = navigator.Update(4.5);
  EXPECT_EQ(out.forces.victims, Vec2::Zero());
}

TEST(NavigatorTest, AVictimCueNearAKnownVictimDoesNotAttract) {
  Navigator navigator(Options(Mode::kExplore));
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 25);
  // Found already, and a teammate stays with it: neither the report nor a cue of it attracts.
  navigator.SetTeammate("robot2", Vec2(0.5, 4), /*stopped_at_victim=*/true);
  navigator.SetVictim("robot2/1", Victim{Vec2(0, 4), 0.9});
  navigator.SetVictimCue(Vec2(0.3, 3.2), 0);
  EXPECT_EQ(navigator.Update(0).forces.victims, Vec2::Zero());
  // A cue elsewhere does.
  navigator.SetVictimCue(Vec2(4, 0), 0.1);
  EXPECT_GT(navigator.Update(0.1).forces.victims.x(), 0);
}

TEST(NavigatorTest, DetectsBeingStuckAndEscapes) {
  NavigatorOptions options = Options(Mode::kGoal);
  Navigator navigator(options);
  navigator.HandleOrder(GoalOrder(Vec2(10, 0)));
  Scan(&navigator, 25);
  NavigationOutput out;
  double t = 0;
  for (; t < options.stuck_window_s + 0.5; t += 0.1) {  // it never moves
    navigator.SetPose(Pose2{Vec2(0, 0), 0}, t);
    out = navigator.Update(t);
    if (out.mode == Mode::kStuck) break;
  }
  EXPECT_EQ(out.mode, Mode::kStuck);
  EXPECT_TRUE(out.new_repeller);
  for (double end = t + options.escape_duration_s + 0.2; t < end; t += 0.1) {
    navigator.SetPose(Pose2{Vec2(0, 0.02 * t), 0}, t);
    out = navigator.Update(t);
  }
  EXPECT_EQ(out.mode, Mode::kGoal);  // back to its task
}

TEST(NavigatorTest, ExploresTowardsUnclearedSpaceAndAvoidsAWallAhead) {
  Navigator navigator(Options(Mode::kExplore));
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 6);
  NavigationOutput out = navigator.Update(0);
  EXPECT_GT(out.forces.uncleared.norm(), 0);
  // A wall across the way 0.5 m ahead: the wall force pushes back and the safety layer
  // allows no more than it can brake in before the 0.38 m clearance (0.36 m/s).
  navigator.SetWalls({{Vec2(0.5, -3), Vec2(0.5, 3)}});
  Scan(&navigator, 0.5);
  out = navigator.Update(0.1);
  EXPECT_LT(out.forces.walls.x(), 0);
  EXPECT_LT(out.linear_mps, 0.37);
}

// Open floor scanned once from the origin facing +x; the camera has cleared its 60 degrees
// ahead within 3.5 m. The robot then stands at (2.5, 0), inside that wedge, facing +y (left):
// the nearest uncleared cells, past the wedge's 3.5 m rim, are to its right (+x); the next
// nearest, past the wedge's side, ahead (+y). Both lie well inside the scanned half-disc,
// whose back edge (x = 0, 2.5 m behind) borders unknown ground; the unknown cells between its
// 1-degree beams beyond 5.7 m are no edge. Returns force 4 for a robot in a team of
// `team_size` (alone, solo_turn_cost_m_per_rad replaces the turn cost).
Vec2 ExplorationPull(double turn_cost_m_per_rad, double teammate_margin_m,
                     const std::optional<Vec2>& teammate, double interior_cost_m = 0,
                     double gain_cost_m = 0, int team_size = 2,
                     double solo_turn_cost_m_per_rad = 0.5) {
  NavigatorOptions options = Options(Mode::kExplore);
  options.coverage.clear_range_m = 3.5;  // the geometry above
  options.team_size = team_size;
  options.exploration.turn_cost_m_per_rad = turn_cost_m_per_rad;
  options.exploration.solo_turn_cost_m_per_rad = solo_turn_cost_m_per_rad;
  options.exploration.teammate_margin_m = teammate_margin_m;
  options.exploration.interior_cost_m = interior_cost_m;
  options.exploration.gain_cost_m = gain_cost_m;
  Navigator navigator(options);
  navigator.SetPose(Pose2{Vec2(0, 0), 0}, 0);
  Scan(&navigator, 20);
  if (teammate) navigator.SetTeammate("robot2", *teammate, false);
  navigator.SetPose(Pose2{Vec2(2.5, 0), M_PI / 2}, 0.1);
  return navigator.Update(0.1).forces.uncleared;
}

TEST(NavigatorTest, ExplorationPrefersTargetsAheadByTheirTurnCost) {
  const Vec2 nearest = ExplorationPull(0, 1e12, std::nullopt);
  EXPECT_GT(nearest.x(), std::abs(nearest.y())) << nearest.transpose();  // to the right
  const Vec2 ahead = ExplorationPull(1, 1e12, std::nullopt);
  EXPECT_GT(ahead.y(), std::abs(ahead.x())) << ahead.transpose();
}

TEST(NavigatorTest, ALoneRobotChoosesItsTargetByTheSoloTurnCost) {
  // The team's turn cost (1) would send it ahead; alone, the solo cost decides.
  const Vec2 nearest = ExplorationPull(1, 1e12, std::nullopt, 0, 0, 1, 0);
  EXPECT_GT(nearest.x(), std::abs(nearest.y())) << nearest.transpose();
  const Vec2 ahead = ExplorationPull(0, 1e12, std::nullopt, 0, 0, 1, 1);
  EXPECT_GT(ahead.y(), std::abs(ahead.x())) << ahead.transpose();
}

TEST(NavigatorTest, ExplorationPrefersCellsAtTheMapsEdgeByTheInteriorCost) {
  const Vec2 nearest = ExplorationPull(0, 1e12, std::nullopt, 0);
  EXPECT_GT(nearest.x(), std::abs(nearest.y())) << nearest.transpose();
  // The edge is 2.3 m away, the nearest inside cell about 1 m: 2 m more for being inside
  // makes the edge win, 0.5 m does not.
  const Vec2 edge = ExplorationPull(0, 1e12, std::nullopt, 2);
  EXPECT_LT(edge.x(), -std::abs(edge.y())) << edge.transpose();
  const Vec2 still_inside = ExplorationPull(0, 1e12, std::nullopt, 0.5);
  EXPECT_GT(still_inside.x(), std::abs(still_inside.y())) << still_inside.transpose();
}

TEST(NavigatorTest, ExplorationPrefersTargetsWithMoreUnknownAroundByTheGainCost) {
  // Within 3 m of the nearest cells (to the right) most of the grid is scanned; behind the
  // robot, at the half-disc's back edge, half of it is unknown. Up to 20 m for a known
  // neighbourhood outweighs the 2.3 m the edge is farther; up to 1 m does not.
  const Vec2 unknown_behind = ExplorationPull(0, 1e12, std::nullopt, 0, 20);
  EXPECT_LT(unknown_behind.x(), -std::abs(unknown_behind.y())) << unknown_behind.transpose();
  const Vec2 still_nearest = ExplorationPull(0, 1e12, std::nullopt, 0, 1);
  EXPECT_GT(still_nearest.x(), std::abs(still_nearest.y())) << still_nearest.transpose();
}

TEST(NavigatorTest, ExplorationLeavesCellsATeammateIsNearerTo) {
  // The teammate stands among the nearest cells: they are its; the robot goes ahead instead.
  const Vec2 left_to_teammate = ExplorationPull(0, 0, Vec2(4.0, 0));
  EXPECT_GT(left_to_teammate.y(), std::abs(left_to_teammate.x())) << left_to_teammate.transpose();
  // Nearer by less than the margin: still the robot's own.
  const Vec2 own = ExplorationPull(0, 1.0, Vec2(4.0, 0));
  EXPECT_GT(own.x(), std::abs(own.y())) << own.transpose();
}

// Ranges of a 181-beam, 180-degree scan from `pose` against `walls` (no return beyond 20 m).
std::vector<float> CastScan(const Pose2& pose, const std::vector<Segment2>& walls) {
  std::vector<float> ranges;
  for (int i = 0; i < 181; ++i) {
    const double angle = pose.yaw - M_PI / 2 + i * M_PI / 180;
    const Vec2 d(std::cos(angle), std::sin(angle));
    double best = 20;
    for (const Segment2& w : walls) {
      const Vec2 e = w.end - w.start;
      const double denominator = d.x() * e.y() - d.y() * e.x();
      if (std::abs(denominator) < 1e-12) continue;
      const Vec2 q = w.start - pose.position;
      const double t = (q.x() * e.y() - q.y() * e.x()) / denominator;
      const double u = (q.x() * d.y() - q.y() * d.x()) / denominator;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    ranges.push_back(static_cast<float>(best));
  }
  return ranges;
}

TEST(NavigatorTest, ExploringThroughADoorItFitsThePlannedPathOutweighsTheJambs) {
  // The robot stands 0.5 m before a 1.2 m door (jambs at x = +-0.6, y = 1) into a room
  // beyond; the way it came is walled in. Only through the door is there anything to clear.
  const std::vector<Segment2> walls = {
      {Vec2(-5, 1), Vec2(-0.6, 1)},    {Vec2(0.6, 1), Vec2(5, 1)},
      {Vec2(-0.9, -1), Vec2(-0.9, 1)}, {Vec2(0.9, -1), Vec2(0.9, 1)},
      {Vec2(-0.9, -1), Vec2(0.9, -1)}, {Vec2(-5, 8), Vec2(5, 8)},
      {Vec2(-5, 1), Vec2(-5, 8)},      {Vec2(5, 1), Vec2(5, 8)}};
  const Pose2 pose{Vec2(0, 0.5), M_PI / 2};
  auto run = [&](double path_repulsion_max) {
    NavigatorOptions options = Options(Mode::kExplore);
    options.exploration.path_repulsion_max = path_repulsion_max;
    Navigator navigator(options);
    NavigationOutput out;
    for (int step = 0; step < 5; ++step) {
      navigator.SetPose(pose, 0.1 * step);
      navigator.SetScan(-M_PI / 2, M_PI / 180, CastScan(pose, walls), 20.0, 0.1 * step);
      out = navigator.Update(0.1 * step);
    }
    return out;
  };
  const NavigationOutput planned = run(0.4);
  EXPECT_GT(planned.forces.uncleared.y(), 0.5);  // through the door
  EXPECT_GT(planned.forces.Total().y(), 0);
  EXPECT_GT(planned.linear_mps, 0.1);
  // The paper's full repulsion: both jambs push the robot back out of the door.
  const NavigationOutput paper = run(std::numeric_limits<double>::infinity());
  EXPECT_LT(paper.forces.Total().y(), 0);
}

// A goal behind the closed side of a pocket: the straight pull holds the robot in it. After
// the first stall the goal pulls along a path planned on the grid, through the unknown space
// behind the robot, out of the pocket's open side; the order stays a GOAL.
TEST(NavigatorTest, AStalledGoalIsPlannedAroundThePocket) {
  const std::vector<Segment2> pocket = {{Vec2(-3, 1.5), Vec2(1, 1.5)},
                                        {Vec2(1, 1.5), Vec2(1, -1.5)},
                                        {Vec2(1, -1.5), Vec2(-3, -1.5)}};
  const Pose2 pose{Vec2(0, 0), 0};
  NavigatorOptions options = Options(Mode::kGoal);
  Navigator navigator(options);
  navigator.HandleOrder(GoalOrder(Vec2(5, 0)));
  NavigationOutput out;
  double t = 0;
  for (; t < 0.5; t += 0.1) {
    navigator.SetPose(pose, t);
    navigator.SetScan(-M_PI / 2, M_PI / 180, CastScan(pose, pocket), 20.0, t);
    out = navigator.Update(t);
  }
  EXPECT_GT(out.forces.goal.x(), 0);                  // straight at the goal, into the closed side
  for (; t < options.stuck_window_s + 2; t += 0.1) {  // it never moves
    navigator.SetPose(pose, t);
    navigator.SetScan(-M_PI / 2, M_PI / 180, CastScan(pose, pocket), 20.0, t);
    out = navigator.Update(t);
  }
  EXPECT_EQ(out.mode, Mode::kGoal);
  EXPECT_LT(out.forces.goal.x(), 0);  // out through the open side first
}

TEST(NavigatorTest, WithoutAPoseItCommandsNothing) {
  Navigator navigator(Options(Mode::kExplore));
  Scan(&navigator, 2);
  const NavigationOutput out = navigator.Update(0);
  EXPECT_EQ(out.linear_mps, 0);
  EXPECT_EQ(out.angular_rps, 0);
}

}  // namespace
}  // namespace saviour::navigation
