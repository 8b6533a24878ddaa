# What crosses the air, and how (docs/ROUTING.md, docs/TOPICS.md). Every routing node of a
# mission reads this file. `robots:` rules apply to each robot's own topics ({self} = its id);
# `station:` rules are the station's, repeated per robot where they name {robot}.
# Destinations: station, team (every robot but the sender), {robot}.
# class: must_deliver (acknowledged end to end, kept on disk until then), reliable (every
# sample, repaired from selective acknowledgements), latest_only (newest only, at most one per
# period_s, none older than max_age_s). priority: lower goes first when bandwidth is short
# (default: must_deliver 1, reliable 2, latest_only 3).
robots:
  - {topic: "/{self}/victims", type: saviour_msgs/msg/VictimReport, qos: events,
     class: must_deliver, to: [station, team]}
  - {topic: "/{self}/map_segments", type: saviour_msgs/msg/MapSegment, qos: segments,
     class: reliable, to: [station]}
  - {topic: "/{self}/segment_map", type: saviour_msgs/msg/SegmentMap, qos: state,
     class: latest_only, period_s: 30, resend_on_reconnect: true, to: [station]}
  - {topic: "/{self}/pose", type: geometry_msgs/msg/PoseStamped, qos: state,
     class: latest_only, period_s: 0.5, max_age_s: 2, to: [station]}
  - {topic: "/{self}/status", type: saviour_msgs/msg/RobotStatus, qos: status,
     class: latest_only, period_s: 1, max_age_s: 3, to: [station, team]}
  - {topic: "/{self}/camera/image/compressed", type: sensor_msgs/msg/CompressedImage,
     qos: sensor_data, class: latest_only, period_s: 1, max_age_s: 2, priority: 4,
     to: [station]}
  - {topic: "/{self}/navigation/markers", type: visualization_msgs/msg/MarkerArray,
     qos: sensor_data, class: latest_only, period_s: 1, max_age_s: 2, priority: 4,
     to: [station]}
station:
  - {topic: "/{robot}/command", type: saviour_msgs/msg/OperatorCommand, qos: command,
     class: must_deliver, to: ["{robot}"]}
  - {topic: "/{robot}/teleop", type: geometry_msgs/msg/Twist, qos: teleop,
     class: latest_only, max_age_s: 0.5, to: ["{robot}"]}
  - {topic: /station/victims, type: saviour_msgs/msg/VictimReport, qos: events,
     class: must_deliver, to: [team]}
