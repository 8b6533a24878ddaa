# Two robots and the station on three machines. Start the same file once per machine:
#
#   station$ saviour launch launch_configs/three_hosts.yaml --host station
#   robot1$  saviour launch launch_configs/three_hosts.yaml --host robot1
#   robot2$  saviour launch launch_configs/three_hosts.yaml --host robot2
#
# with the machines' addresses as arguments (station_ip:=..., robot1_ip:=..., robot2_ip:=...)
# and the discovery that the network allows: multicast (a LAN), static_peers (no multicast:
# every host lists the others) or server (the Fast DDS discovery server on the station).
# The simulator stands in for the world on the station; each robot's machine drives its robot
# across the network (docs/MULTI_HOST.md).
arguments:
  station_ip: 10.77.100.1
  robot1_ip: 10.77.100.2
  robot2_ip: 10.77.100.3
  discovery: {default: multicast, description: "multicast, static_peers or server"}
  transport: {default: udp, description: "udp (hosts may share a kernel) or default"}
  domain_base: 20
  world: $(dir)/worlds/office.yaml
  speed: {default: "0.3", description: forward speed each robot's driver commands (m/s)}

hosts:
  station: {address: $(arg station_ip)}
  robot1: {address: $(arg robot1_ip)}
  robot2: {address: $(arg robot2_ip)}

discovery:
  mode: $(arg discovery)
  server: station
  transport: $(arg transport)

components:
  - name: sim
    host: station
    executable: saviour-sim
    args: [run, --world, $(arg world), --robots, "2", --domain-base, $(arg domain_base)]
    required: true

robots: 2
robot_template:
  host: $(robot)
  components:
    # Until navigation lands, a fixed command stands in for it.
    - name: driver
      executable: saviour
      args: [topic, pub, /$(robot)/cmd_vel, geometry_msgs/msg/Twist,
             "{linear: {x: $(arg speed)}}", --qos, teleop, --rate, "10"]
      domain: $(eval $(arg domain_base) + $(index))
      respawn: true
