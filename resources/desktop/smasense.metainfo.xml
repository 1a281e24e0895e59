<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.sma_selfsense.smasense</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>SMA SelfSense</name>
  <summary>Self-sensing of shape memory alloy wire actuators</summary>
  <description>
    <p>
      SMA SelfSense turns a shape memory alloy (SMA) wire actuator into its own sensor: a Kalman
      filter fed the applied voltage and the measured resistance estimates the wire's temperature
      and stress and from them the displacement.
    </p>
    <p>
      It drives a simulated rig or an Arduino data acquisition board with a lab supply, records every
      run as a CSV file with its metadata, replays and analyses recordings, and calibrates the wire's
      parameters.
    </p>
  </description>
  <launchable type="desktop-id">smasense.desktop</launchable>
  <provides>
    <binary>smasense</binary>
    <binary>smasense-cli</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="@SMA_RELEASE_DATE@"/>
  </releases>
</component>
