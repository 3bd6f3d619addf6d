<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS participant defaults for the Hi-Viscont graph (scripts/env.sh points Fast DDS here).
     A short lease: a node that dies (even by kill -9) leaves the graph within 1.5 s, so callers of
     its services learn of it at once instead of at their timeouts (Fast DDS's default is 20 s). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="hiviscont_default" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
          <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
