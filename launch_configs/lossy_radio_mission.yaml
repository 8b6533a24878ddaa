# The default mission over a bad radio: 30 % of the frames lost on every hop on top of the
# propagation model, and 50 kB/s per link. Victim reports and orders must still all arrive
# (must-deliver), map segments are repaired, poses and images thin out (docs/ROUTING.md).
#
#   build/bin/saviour launch launch_configs/lossy_radio_mission.yaml [air_loss:=0.5]
arguments:
  robots: 3
  domain_base: 10
  air_loss: 0.3
  air_bandwidth: 50000
  duration: {default: 0, description: "simulated seconds (0 = until Ctrl-C)"}
components:
  - include: mission.yaml
    arguments:
      robots: $(arg robots)
      domain_base: $(arg domain_base)
      air_loss: $(arg air_loss)
      air_bandwidth: $(arg air_bandwidth)
      duration: $(arg duration)
