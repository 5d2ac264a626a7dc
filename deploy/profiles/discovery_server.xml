<?xml version="1.0" encoding="UTF-8" ?>
<!-- Opt-in Discovery Server client profile. Start the server on the robot with
       fastdds discovery -i 0 -l <robot ip> -p 11811
     and set the address below to the robot's IP. See README.md beside this file. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="hyfcq_discovery_client">
      <rtps>
        <name>hyfcq_discovery_client</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>192.168.1.10</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
