<!-- One robot of bite_zones: bite's nodes for it, and this package's allocation. -->
<launch>
  <arg name="robot"/>
  <arg name="team"/>
  <arg name="time_scale" default="1"/>
  <arg name="inconsistent" default="false"/>
  <include file="$(find bite)/launch/robot.launch">
    <arg name="package" value="bite_zones"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="time_scale" value="$(arg time_scale)"/>
    <arg name="output" value="log"/>
  </include>
  <group ns="$(arg robot)">
    <node name="allocate_zones" pkg="bite_zones" type="allocate_zones.py" output="log">
      <param name="robot" value="$(arg robot)"/>
      <param name="inconsistent" value="$(arg inconsistent)"/>
    </node>
  </group>
</launch>
