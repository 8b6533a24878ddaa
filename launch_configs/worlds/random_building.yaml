# A seeded random building, 200 x 200 m, for scale tests: corridors every 25 m, rooms split
# recursively with a door in every wall, 40 victims, 16 robot starts by the station.
# Change the seed for another building. Format: components/simulator/README.md.
name: random_building
radio: {path_loss_exponent: 1.8, noise_stddev_db: 2.0}
generator:
  kind: random_building
  width_m: 200
  height_m: 200
  seed: 7
  victims: 40
  robot_starts: 16
