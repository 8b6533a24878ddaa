# A small, fast mission for tests and quick checks: two robots in the test room, twice real
# time, one simulated minute.
arguments:
  domain_base: 90
  air_domain: "$(eval $(arg domain_base) + 9)"
  robot_dds: fastdds
  world: {default: $(dir)/worlds/test_room.yaml, description: "a world with the test room's start poses"}
  air_loss: 0
  record: "true"
  station_host: ""
  duration: 60
  http_port: 8080
  secure: false
  keystore: $(dir)/../keystore
components:
  - include: mission.yaml
    arguments:
      robots: 2
      world: $(arg world)
      start_robot1: "2 4 0"
      start_robot2: "2 6 0"
      domain_base: $(arg domain_base)
      air_domain: $(arg air_domain)
      robot_dds: $(arg robot_dds)
      air_loss: $(arg air_loss)
      record: $(arg record)
      station_host: $(arg station_host)
      real_time_factor: 2
      duration: $(arg duration)
      http_port: $(arg http_port)
      station_position: "1 1"
      secure: $(arg secure)
      keystore: $(arg keystore)
