<!-- One BITE robot in its own namespace: knowledge base, main node, standard services. -->
<launch>
  <arg name="package" default="bite" doc="package whose plan.xml and BehaviorLauncher.py to run"/>
  <arg name="robot" doc="this robot's name (also its namespace)"/>
  <arg name="team" doc="the whole starting team, comma-separated"/>
  <arg name="time_scale" default="1" doc="plan seconds per wall second (global /bite/time_scale)"/>
  <arg name="services" default="true" doc="serve the standard allocation and vote methods (StandardMethods.py)"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"
       doc="start BITE.py and KnowledgeBase.py again when they die: the robot rejoins the team where the team is, its knowledge base is caught up"/>

  <param name="/bite/time_scale" value="$(arg time_scale)"/>

  <group ns="$(arg robot)">
    <!-- Allocate.py's and Vote.py's services, from one process (see the user guide) -->
    <node if="$(arg services)" name="standard_methods" pkg="bite" type="StandardMethods.py"
          args="$(arg robot)" output="log"/>
    <node name="knowledge_base" pkg="bite" type="KnowledgeBase.py" respawn="$(arg respawn)"
          args="$(arg package) $(arg robot) $(arg team)" output="log"/>
    <node name="bite" pkg="bite" type="BITE.py" respawn="$(arg respawn)"
          args="$(arg package) $(arg robot) $(arg team)" output="$(arg output)"/>
  </group>
</launch>
