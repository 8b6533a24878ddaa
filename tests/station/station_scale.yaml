# The station's scale measurement (docs/PERFORMANCE.md, "Operator station"): N robots in the
# generated 200 x 200 m building, SLAM and exploring navigation per robot (no victim
# detection, to leave the shared machine some air), and the station with the TEMPORARY
# --direct bypass. Robot k starts at (12.5 + k, 11.9 | 13.1), as the generator places them.
#   saviour launch tests/station/station_scale.yaml robots:=8 robot_list:=robot1,...,robot8 \
#       direct:=robot1=90,...,robot8=97
arguments:
  robots: 8
  robot_list: null
  direct: null
  domain_base: 89
  http_port: 18086
  photos_dir: /tmp/saviour_station_scale_photos
  y_1: "11.9"
  y_0: "13.1"
components:
  - name: sim
    executable: saviour-sim
    args: [run, --world, $(dir)/../../launch_configs/worlds/random_building.yaml,
           --robots, $(arg robots), --domain-base, $(arg domain_base)]
    required: true
  - name: station
    executable: saviour-station
    args: [run, --robots, $(arg robot_list), --use-sim-time, --direct, $(arg direct),
           --http, "127.0.0.1:$(arg http_port)", --photos-dir, $(arg photos_dir),
           --station-position, "12.5", "12.5"]
    domain: $(arg domain_base)
    wait_for: [{topic: /clock, domain: $(arg domain_base)}]
robots: $(arg robots)
robot_template:
  components:
    - name: slam
      executable: saviour-slam
      args: [node, --robot, $(robot), --use-sim-time, --initial-pose,
             "$(eval 12 + $(index)).5", "$(arg y_$(eval $(index) % 2))", "0"]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /clock}]
    - name: navigation
      executable: saviour-navigation
      args: [node, --robot, $(robot), --use-sim-time, --mode, explore]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /$(robot)/pose}]
