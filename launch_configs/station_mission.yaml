# The default mission (mission.yaml: collapsed building, 3 robots) with the operator station:
#
#   build/bin/saviour launch launch_configs/station_mission.yaml      # then open http://127.0.0.1:8080/
#
# The station reads each robot on its onboard domain with the TEMPORARY --direct bypass of the
# radio (docs/STATION.md) until routing carries the station domain's topics; then --direct goes.
# With other robot counts or domains, give the lists to match:
#   robots:=2 robot_list:=robot1,robot2 direct:=robot1=11,robot2=12
arguments:
  robots: 3
  robot_list: robot1,robot2,robot3
  direct: {default: "robot1=11,robot2=12,robot3=13", description: "robot=onboard domain, for --direct"}
  domain_base: 10
  http_port: 8080
  photos_dir: {default: station_photos, description: where the station saves victim photos}
  duration: 0
  world: $(dir)/worlds/collapsed_building.yaml
components:
  - include: mission.yaml
    arguments:
      robots: $(arg robots)
      world: $(arg world)
      domain_base: $(arg domain_base)
      duration: $(arg duration)
  - name: station
    executable: saviour-station
    args: [run, --robots, $(arg robot_list), --use-sim-time, --direct, $(arg direct),
           --http, "127.0.0.1:$(arg http_port)", --photos-dir, $(arg photos_dir),
           --station-position, "0.8", "30"]
    domain: $(arg domain_base)
    wait_for: [{topic: /clock, domain: $(arg domain_base)}]
