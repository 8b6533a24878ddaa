# The test mission (test_mission.yaml: two robots in the test room) on three machines: the
# simulator, station, recorder and report on one, each robot's components on its own. Start
# the same file once per machine:
#
#   station$ saviour launch launch_configs/three_host_mission.yaml --host station
#   robot1$  saviour launch launch_configs/three_host_mission.yaml --host robot1
#   robot2$  saviour launch launch_configs/three_host_mission.yaml --host robot2
#
# with the machines' addresses as arguments (station_ip:=..., robot1_ip:=..., robot2_ip:=...).
# Between the machines go the simulator's sensor traffic and commands (it stands in for the
# robots' hardware), the air domain, and what the station's recorder records (docs/MULTI_HOST.md).
arguments:
  station_ip: 10.77.100.1
  robot1_ip: 10.77.100.2
  robot2_ip: 10.77.100.3
  discovery: {default: multicast, description: "multicast, static_peers or server"}
  transport: {default: udp, description: "udp (hosts may share a kernel) or default"}
  domain_base: 90
  air_domain: "$(eval $(arg domain_base) + 9)"
  duration: 60
  world: {default: $(dir)/worlds/test_room.yaml, description: "a world with the test room's start poses"}
  http_port: 8080

hosts:
  station: {address: $(arg station_ip)}
  robot1: {address: $(arg robot1_ip)}
  robot2: {address: $(arg robot2_ip)}

discovery:
  mode: $(arg discovery)
  server: station
  transport: $(arg transport)

components:
  - include: test_mission.yaml
    arguments:
      domain_base: $(arg domain_base)
      air_domain: $(arg air_domain)
      duration: $(arg duration)
      world: $(arg world)
      http_port: $(arg http_port)
      station_host: station
