<!-- bite_zones with robots w1..w5, each in its own namespace: bite's robot.launch for
     the engine, knowledge base and standard methods, and this package's allocate_zones. -->
<launch>
  <arg name="time_scale" default="1"/>
  <arg name="inconsistent" default="false"/>
  <arg name="team" value="w1,w2,w3,w4,w5"/>
  <include file="$(find bite_zones)/launch/zone_robot.launch" pass_all_args="true">
    <arg name="robot" value="w1"/>
  </include>
  <include file="$(find bite_zones)/launch/zone_robot.launch" pass_all_args="true">
    <arg name="robot" value="w2"/>
  </include>
  <include file="$(find bite_zones)/launch/zone_robot.launch" pass_all_args="true">
    <arg name="robot" value="w3"/>
  </include>
  <include file="$(find bite_zones)/launch/zone_robot.launch" pass_all_args="true">
    <arg name="robot" value="w4"/>
  </include>
  <include file="$(find bite_zones)/launch/zone_robot.launch" pass_all_args="true">
    <arg name="robot" value="w5"/>
  </include>
</launch>
