<!-- One BITE robot in its own namespace: knowledge base, and the main node, which also
     serves the standard allocation and vote methods. -->
<launch>
  <arg name="package" default="bite" doc="package whose plan.xml and BehaviorLauncher.py to run"/>
  <arg name="robot" doc="this robot's name (also its namespace)"/>
  <arg name="team" doc="the whole starting team, comma-separated"/>
  <arg name="time_scale" default="1" doc="plan seconds per wall second (global /bite/time_scale)"/>
  <arg name="services" default="true"
       doc="BITE.py serves the standard allocation and vote methods itself (the services of StandardMethods.py, under the same names); false when your own nodes serve those names"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"
       doc="start BITE.py and KnowledgeBase.py again when they die: the robot rejoins the team where the team is, its knowledge base is caught up"/>

  <param name="/bite/time_scale" value="$(arg time_scale)"/>

  <group ns="$(arg robot)">
    <node name="knowledge_base" pkg="bite" type="KnowledgeBase.py" respawn="$(arg respawn)"
          args="$(arg package) $(arg robot) $(arg team)" output="log"/>
    <node name="bite" pkg="bite" type="BITE.py" respawn="$(arg respawn)"
          args="$(arg package) $(arg robot) $(arg team)" output="$(arg output)">
      <param name="serve_standard_methods" value="$(arg services)"/>
    </node>
  </group>
</launch>
