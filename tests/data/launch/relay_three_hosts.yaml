# The relay scenario on three machines (tests/routing/routing_hosts_test.cc): the station host
# runs the simulator (relay corridor world) and the station's routing, each robot host its
# routing. Only the air domain and the simulator's sensor traffic cross the (lossy) network.
arguments:
  station_ip: 10.77.104.1
  robot1_ip: 10.77.104.2
  robot2_ip: 10.77.104.3
  domain_base: 164
  air_domain: 224
  world: $(dir)/../worlds/relay_corridor.yaml

hosts:
  station: {address: $(arg station_ip)}
  robot1: {address: $(arg robot1_ip)}
  robot2: {address: $(arg robot2_ip)}

discovery:
  mode: multicast
  transport: udp

components:
  - name: sim
    host: station
    executable: saviour-sim
    args: [run, --world, $(arg world), --robots, "2", --domain-base, $(arg domain_base),
           --real-time-factor, "2", -p, "camera_enabled:=false"]
    required: true
  - name: station_routing
    host: station
    executable: saviour-routing
    args: [node, --id, station, --team, $(team), --air-domain, $(arg air_domain), --use-sim-time]
    domain: $(arg domain_base)

robots: 2
robot_template:
  host: $(robot)
  components:
    - name: routing
      executable: saviour-routing
      args: [node, --id, $(robot), --team, $(team), --air-domain, $(arg air_domain),
             --use-sim-time]
      domain: $(eval $(arg domain_base) + $(index))
