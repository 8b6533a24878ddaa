# The default rescue mission: the simulator with its robots, every robot's components as
# separate processes on real DDS. Run it with
#
#   build/bin/saviour launch launch_configs/mission.yaml [robots:=2] [world:=...] [robot_dds:=cyclonedds]
#       [secure:=true]
#
# Robot k's onboard domain is domain_base + k, the station's is domain_base, and only the
# routing components join the air domain (docs/TOPICS.md, docs/ROUTING.md).
arguments:
  robots: {default: 3, description: "robots (each needs a start pose: start_robotK for 1..4, or start_poses)"}
  world: $(dir)/worlds/collapsed_building.yaml
  textures: {default: $(dir)/textures, description: "victim appearances (victim_*.png) the simulator's camera draws"}
  # Where the mission deploys each robot (x y yaw in the map frame): SLAM starts there.
  start_robot1: "1.2 29.4 0"
  start_robot2: "1.2 30.6 0"
  start_robot3: "2.4 29.4 0"
  start_robot4: "2.4 30.6 0"
  start_poses: {default: "$(arg start_robot1) $(arg start_robot2) $(arg start_robot3) $(arg start_robot4)",
                description: "every robot's start, x y yaw per robot in order (for more than 4 robots)"}
  domain_base: 10
  air_domain: {default: "$(eval $(arg domain_base) + 9)", description: "DDS domain of the radio"}
  air_loss: {default: 0, description: "extra loss per radio hop, 0..0.99 (on top of the propagation model)"}
  air_bandwidth: {default: 200000, description: "radio bandwidth per link, bytes/s"}
  station_dds: {default: fastdds, description: DDS vendor of the simulator and station}
  robot_dds: {default: fastdds, description: DDS vendor of every robot's components}
  real_time_factor: 1
  duration: {default: 0, description: "simulated seconds, then the mission ends (0 = until Ctrl-C)"}
  seed: 1
  navigation_mode: {default: explore, description: "explore (autonomous from the start) or idle"}
  victim_stay_s: {default: 0, description: "seconds a robot stays at a victim it reached, then explores on (0 = for good)"}
  record: {default: "true", description: "record the station's and every robot's domain to <run folder>/mission.mcap"}
  station: {default: "true", description: "run the operator station (web interface on http://127.0.0.1:<http_port>/)"}
  http_port: 8080
  station_position: {default: "0.8 30", description: "where the station stands (x y, map frame), for the map and the radio view"}
  secure: {default: false, description: "DDS Security: each component authenticates with its own certificate, traffic is encrypted (docs/SECURITY.md)"}
  keystore: {default: $(dir)/../keystore, description: "keystore folder for secure:=true (made on first use)"}
  # On several machines (a launch file that includes this one names them under hosts:, as
  # three_host_mission.yaml does): the host of the simulator, station, recorder and report
  # ("" = every host). Robot K's components run on the host named robotK if there is one.
  station_host: ""

# With secure:=true every component authenticates as its enclave (robot1/slam -> /robot1/slam)
# of the keystore, which is created with launch_configs/security_policy.yaml if missing.
security: {enabled: $(arg secure), keystore: $(arg keystore), create: true}

defaults:
  host: $(arg station_host)

components:
  - name: sim
    executable: saviour-sim
    args: [run, --world, $(arg world), --robots, $(arg robots), --domain-base, $(arg domain_base),
           --real-time-factor, $(arg real_time_factor), --duration, $(arg duration),
           --seed, $(arg seed), --textures, $(arg textures)]
    dds: $(arg station_dds)
    required: true
  # Everything but raw camera frames (the 1 Hz JPEGs are kept), replayable with saviour bag play.
  - name: recorder
    executable: saviour-bag
    args: [record, -o, $(run_dir)/mission.mcap, --domain-range, $(arg domain_base),
           "$(eval $(arg domain_base) + $(arg robots))", --all, --exclude, ".*/camera/image$",
           --quiet]
    dds: $(arg station_dds)
    enclave: /bag
    enabled: $(arg record)
  # When the mission ends: the report over the recording, in $(run_dir)/report/index.html.
  - name: report
    executable: saviour-report
    args: [$(run_dir), --world, $(arg world)]
    on_shutdown: true
    enabled: $(arg record)
  - name: station
    executable: saviour-station
    args: [run, --robots, $(team), --use-sim-time, --http, "127.0.0.1:$(arg http_port)",
           --photos-dir, $(run_dir)/victims, --station-position,
           "$(word 1 $(arg station_position))", "$(word 2 $(arg station_position))"]
    domain: $(arg domain_base)
    dds: $(arg station_dds)
    wait_for: [{topic: /clock}]
    enclave: /station/comstation
    enabled: $(arg station)
  - name: station_routing
    executable: saviour-routing
    args: [node, --id, station, --team, $(team), --air-domain, $(arg air_domain),
           --air-loss, $(arg air_loss), --bandwidth, $(arg air_bandwidth), --seed, $(arg seed),
           --use-sim-time]
    domain: $(arg domain_base)
    dds: $(arg station_dds)
    wait_for: [{topic: /clock}]
    enclave: /station/routing
    respawn: true

robots: $(arg robots)
robot_template:
  dds: $(arg robot_dds)
  components:
    - name: routing
      executable: saviour-routing
      args: [node, --id, $(robot), --team, $(team), --air-domain, $(arg air_domain),
             --air-loss, $(arg air_loss), --bandwidth, $(arg air_bandwidth), --seed, $(arg seed),
             --use-sim-time]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /clock}]
      respawn: true
    - name: slam
      executable: saviour-slam
      args: [node, --robot, $(robot), --use-sim-time, --initial-pose,
             "$(word $(eval 3 * $(index) - 2) $(arg start_poses))",
             "$(word $(eval 3 * $(index) - 1) $(arg start_poses))",
             "$(word $(eval 3 * $(index)) $(arg start_poses))"]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /clock}]
      respawn: true
    - name: victims
      executable: saviour-victims
      args: [node, --robot, $(robot), --use-sim-time]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /$(robot)/pose}]
      respawn: true
    - name: navigation
      executable: saviour-navigation
      args: [node, --robot, $(robot), --team, $(team), --use-sim-time, --mode,
             $(arg navigation_mode), -p, "victim_stay_s:=$(arg victim_stay_s)"]
      domain: $(eval $(arg domain_base) + $(index))
      wait_for: [{topic: /$(robot)/pose}]
      respawn: true
