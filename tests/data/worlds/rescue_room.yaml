# The mission scenario test's world (tests/mission/mission_launch_test.cc): the test room of
# launch_configs/worlds/test_room.yaml with a second victim, sitting in the robots' own room,
# so a short mission can find one. Format: components/simulator/README.md.
name: rescue_room
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 1.5, noise_stddev_db: 2.0}
station: [1, 1]
robots:
  - {id: robot1, pose: [2, 4, 0]}
  - {id: robot2, pose: [2, 6, 0]}
walls:
  - {polyline: [[0, 0], [10, 0], [10, 8], [0, 8]], closed: true}
  - {from: [6, 0], to: [6, 3]}
  - {from: [6, 4], to: [6, 6]}
  - {from: [6, 7], to: [6, 8]}
obstacles:
  - {box: {center: [3.5, 1.5], size: [1.0, 0.6]}}
debris:
  - {polygon: [[8, 1], [8.6, 1.2], [8.3, 1.7]]}
doors:
  - {id: door1, from: [6, 3], to: [6, 4], open: true}
  - {id: door2, from: [6, 6], to: [6, 7], open: false}
victims:
  - {id: victim1, position: [8.5, 5], yaw_rad: 1.57, posture: lying, appearance: 0}
  - {id: victim2, position: [4.5, 7.4], yaw_rad: -1.57, posture: sitting, appearance: 0}
