# The default mission with a mixed fleet: the robots' components on Cyclone DDS, the
# simulator and station on Fast DDS (docs/VENDORS.md).
arguments:
  robots: 3
  domain_base: 10
components:
  - include: mission.yaml
    arguments:
      robots: $(arg robots)
      domain_base: $(arg domain_base)
      station_dds: fastdds
      robot_dds: cyclonedds
