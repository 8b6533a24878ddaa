# Who may publish and subscribe what when security is on (docs/SECURITY.md). It follows the
# topic table in docs/TOPICS.md. `saviour keystore create` turns it into the signed governance
# and `saviour keystore add DIR NAME` into NAME's signed permissions.
#
# An enclave is one identity: a component of one robot (/robot1/navigation), a station
# component (/station/routing) or a tool (/bag). In an enclave name `<robot>` matches one name
# component (robot1) and stands for it in that enclave's topics; an exact name wins over a
# template. Topics are ROS names (/robot1/cmd_vel is DDS topic rt/robot1/cmd_vel); `*` matches
# any characters (DDS Security's fnmatch rule). What an enclave does not list it may not do.
version: 1

# The domain ids the grants cover (a mission's onboard, station and air domains); at most
# 230, the largest id Cyclone's governance parser accepts.
domains: {min: 0, max: 230}

# Protection for every topic (OMG DDS Security 1.1 governance): NONE, SIGN or ENCRYPT.
governance:
  allow_unauthenticated_participants: false
  enable_join_access_control: true
  rtps_protection: SIGN
  discovery_protection: ENCRYPT
  liveliness_protection: ENCRYPT
  metadata_protection: ENCRYPT
  data_protection: ENCRYPT

enclaves:
  # The simulator plays every robot's sensors and actuators and the radio. It reads victim
  # reports only to score them against the ground truth.
  /sim:
    publish: [/clock, /sim/signal_matrix, /sim/ground_truth, /*/scan, /*/odom, /*/battery,
              /*/camera/image, /*/camera/image/compressed]
    subscribe: [/*/cmd_vel, /*/victims]

  /<robot>/slam:
    publish: [/<robot>/pose, /<robot>/slam/odom, /<robot>/map_segments, /<robot>/segment_map,
              /<robot>/trajectory, /<robot>/slam/markers]
    subscribe: [/clock, /<robot>/scan, /<robot>/odom]

  # Only a robot's own navigation (and the station's routing) may drive it.
  /<robot>/navigation:
    publish: [/<robot>/cmd_vel, /<robot>/status, /<robot>/repellers, /<robot>/navigation/markers]
    subscribe: [/clock, /<robot>/scan, /<robot>/pose, /<robot>/slam/odom, /<robot>/battery,
                /<robot>/map_segments, /<robot>/segment_map, /<robot>/links, /<robot>/command,
                /<robot>/teleop, /*/status, /*/victims, /<robot>/victim_cues]

  /<robot>/victims:
    publish: [/<robot>/victims, /<robot>/victim_cues]
    subscribe: [/clock, /<robot>/scan, /<robot>/pose, /<robot>/camera/image, /*/victims]

  # A robot's radio: it re-publishes what the station and teammates send it.
  /<robot>/routing:
    publish: [/air/frames, /<robot>/links, /<robot>/routes, /<robot>/command, /<robot>/teleop,
              /*/status, /*/victims, /station/victims]
    subscribe: [/clock, /air/frames, /sim/signal_matrix, /<robot>/pose, /<robot>/map_segments,
                /<robot>/segment_map, /<robot>/victims, /<robot>/status,
                /<robot>/camera/image/compressed, /<robot>/navigation/markers]

  # The station's radio: it may also drive any robot (an operator's stop).
  /station/routing:
    publish: [/air/frames, /*/pose, /*/map_segments, /*/segment_map, /*/victims, /*/status,
              /*/camera/image/compressed, /*/navigation/markers, /*/links, /station/routes,
              /*/cmd_vel]
    subscribe: [/clock, /air/frames, /sim/signal_matrix, /*/command, /*/teleop,
                /station/victims]

  /station/comstation:
    publish: [/*/command, /*/teleop, /station/victims, /station/map, /station/markers]
    subscribe: [/clock, /*/pose, /*/map_segments, /*/segment_map, /*/victims, /*/status,
                /*/camera/image/compressed, /*/navigation/markers, /*/links, /station/routes]

  # A team member at the station with the command-line tools: reads everything, orders robots.
  /station/operator:
    publish: [/*/command, /*/teleop, /station/victims]
    subscribe: ["*"]

  # Recorder and player of a team member, and the launcher watching a mission start.
  /bag:
    publish: ["*"]
    subscribe: ["*"]
  /launch:
    publish: []
    subscribe: ["*"]
  # The mission report reads the recording from disk and joins no domain: nothing at all.
  /report:
    publish: []
    subscribe: []

  # A guest (a visitor's laptop, a press screen): where the robots are and how they are, but no
  # victim reports, no camera, and no way to command anything.
  /observer:
    publish: []
    subscribe: [/clock, /*/pose, /*/status, /station/map]
