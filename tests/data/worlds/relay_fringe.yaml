# The routing stress world: a 30 x 4 m corridor (path-loss exponent 5: about 14.7 m range, full
# quality within about 11 m). robot2 at x = 13.5 hears the station directly, but at the edge of
# its range (delivery ratio about 0.6); robot1 at x = 7 hears both cleanly. With relaying the
# routes go through robot1, without it over the lossy direct link.
name: relay_fringe
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 5.0, noise_stddev_db: 1.0}
station: [1, 2]
robots:
  - {id: robot1, pose: [7, 1, 0]}
  - {id: robot2, pose: [13.5, 3, 0]}
walls:
  - {polyline: [[0, 0], [30, 0], [30, 4], [0, 4]], closed: true}
