# A 30 x 4 m corridor for routing scenarios. Path-loss exponent 5 gives the radio a range of
# about 14.7 m (full quality within about 11 m): robot1 at x = 9 hears the station and robot2;
# robot2 at x = 17 is out of the station's range and reports through robot1. Driving robot1
# past x = 16 breaks the only path to the station.
name: relay_corridor
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 5.0, noise_stddev_db: 1.0}
station: [1, 2]
robots:
  - {id: robot1, pose: [9, 1, 0]}
  - {id: robot2, pose: [17, 3, 0]}
  - {id: robot3, pose: [9, 3, 0]}
walls:
  - {polyline: [[0, 0], [30, 0], [30, 4], [0, 4]], closed: true}
