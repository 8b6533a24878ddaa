# The station's browser test (tests/station/station_browser_test.mjs): the test room with two
# exploring robots (simulator, SLAM, victim detection and navigation per robot, from
# launch_configs/mission.yaml) and the operator station on top. Domains 93 (station), 94, 95.
# The station reads the robots on its own domain, where the routing components deliver them over
# the emulated radio (air domain 99). Aligning a robot of unknown start (--unknown-start) is
# left to the unit tests: the test room is too symmetric for it to be reliable live.
arguments:
  domain_base: 93
  http_port: 18085
  photos_dir: {default: /tmp/saviour_station_photos, description: where victim photos go}
  duration: 0
  real_time_factor: 1
components:
  - include: ../../launch_configs/mission.yaml
    arguments:
      robots: 2
      world: $(dir)/../../launch_configs/worlds/test_room.yaml
      start_robot1: "2 4 0"
      start_robot2: "2 6 0"
      domain_base: $(arg domain_base)
      real_time_factor: $(arg real_time_factor)
      duration: $(arg duration)
      air_domain: 99
      record: "false"
      station: "false"
  - name: station
    executable: saviour-station
    args: [run, --robots, "robot1,robot2", --use-sim-time,
           --http, "127.0.0.1:$(arg http_port)", --photos-dir, $(arg photos_dir),
           --station-position, "1", "1"]
    domain: $(arg domain_base)
    wait_for: [{topic: /clock, domain: $(arg domain_base)}]
