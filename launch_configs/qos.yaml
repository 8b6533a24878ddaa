# Saviour's named QoS profiles: one vendor-neutral file that every backend maps onto its
# vendor's policies (docs/QOS.md). Keys per profile:
#   reliability: reliable | best_effort         durability: volatile | transient_local
#   history: keep_last | keep_all               depth: N (keep_last)
#   deadline_s, lifespan_s, liveliness_lease_s: seconds (optional)
#   liveliness: automatic | manual_by_topic     heartbeat_period_s: reliable writers' heartbeat
#   max_blocking_s: how long a reliable Publish may wait for acknowledgements when the
#     writer's history is full before it fails (default 0.1)
#   max_samples: resource limit for keep_all (optional; default unlimited)
profiles:
  # Interactive defaults, like ROS 2's.
  default:
    reliability: reliable
    durability: volatile
    history: keep_last
    depth: 10

  # Scans, odometry, camera images: the newest sample matters, a lost one does not.
  sensor_data:
    reliability: best_effort
    durability: volatile
    history: keep_last
    depth: 5

  # /clock: only the latest tick.
  clock:
    reliability: best_effort
    durability: volatile
    history: keep_last
    depth: 1

  # Latest state (pose, route table, full segment map): late joiners get the last sample.
  state:
    reliability: reliable
    durability: transient_local
    history: keep_last
    depth: 1

  # Incremental map segments: reliable and replayed to late joiners (per robot instance).
  segments:
    reliability: reliable
    durability: transient_local
    history: keep_last
    depth: 1000
    heartbeat_period_s: 0.1

  # Victim reports and other events that must never be lost: a full history makes Publish
  # wait for acknowledgements (up to 5 s) rather than fail.
  events:
    reliability: reliable
    durability: transient_local
    history: keep_all
    heartbeat_period_s: 0.1
    max_blocking_s: 5.0

  # Operator commands and goals: reliable, not replayed to late joiners.
  command:
    reliability: reliable
    durability: volatile
    history: keep_last
    depth: 10

  # cmd_vel: the newest velocity only; a stale one is worse than none.
  teleop:
    reliability: best_effort
    durability: volatile
    history: keep_last
    depth: 1
    lifespan_s: 0.5

  # RadioFrames in the air domain: the routing layer does its own end-to-end acknowledgement.
  radio:
    reliability: best_effort
    durability: volatile
    history: keep_last
    depth: 100

  # RobotStatus: latest state, and a robot that stops reporting is noticed within 2 s.
  status:
    reliability: reliable
    durability: transient_local
    history: keep_last
    depth: 1
    deadline_s: 2.0
    liveliness: automatic
    liveliness_lease_s: 2.0
