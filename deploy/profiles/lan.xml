<?xml version="1.0" encoding="UTF-8" ?>
<!-- Opt-in LAN profile: Fast DDS builtin transports with multicast discovery on every
     interface. Never used by default; see README.md beside this file. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="hyfcq_lan">
      <rtps>
        <name>hyfcq_lan</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
