# A U-shaped trap for the navigation tests: a 16 x 10 m room, the robot at the left, the goal
# at the right behind a U whose closed side faces the goal and whose opening faces the robot,
# so the straight line to the goal leads into the pocket (a local minimum of the field).
# The U: 3 m deep, 3 m wide inside. Format: components/simulator/README.md.
name: u_trap
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 1.5, noise_stddev_db: 2.0}
station: [1, 1]
robots:
  - {id: robot1, pose: [2, 5, 0]}
walls:
  - {polyline: [[0, 0], [16, 0], [16, 10], [0, 10]], closed: true}
  - {polyline: [[6, 3.5], [9, 3.5], [9, 6.5], [6, 6.5]]}
