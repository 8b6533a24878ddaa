# A straight corridor with one victim sitting by the wall, facing down the corridor, for the
# victim detection process test (tests/victims/victim_process_test.cc): robot1 drives along
# y = 0 and passes it. Format: components/simulator/README.md.
name: corridor_victim
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 1.5, noise_stddev_db: 2.0}
station: [0.5, 0]
robots:
  - {id: robot1, pose: [1, 0, 0]}
walls:
  - {polyline: [[0, -1.5], [14, -1.5], [14, 1.5], [0, 1.5]], closed: true}
obstacles:
  - {box: {center: [10, -1.1], size: [0.6, 0.6]}}
doors:
  - {id: door1, from: [4, 1.5], to: [5, 1.5], open: false}
victims:
  - {id: victim1, position: [7, 0.8], yaw_rad: 3.0, posture: sitting, appearance: 0}
