<!-- One BITE robot in its own namespace: the main node, which also serves the standard
     allocation and vote methods and keeps the robot's knowledge base in its process
     (knowledge:=false starts KnowledgeBase.py as a node of its own instead). -->
<launch>
  <arg name="package" default="bite" doc="package whose plan.xml and BehaviorLauncher.py to run"/>
  <arg name="robot" doc="this robot's name (also its namespace)"/>
  <arg name="team" doc="the whole starting team, comma-separated"/>
  <arg name="time_scale" default="1" doc="plan seconds per wall second (global /bite/time_scale)"/>
  <arg name="services" default="true"
       doc="BITE.py serves the standard allocation and vote methods itself (the services of StandardMethods.py, under the same names); false when your own nodes serve those names"/>
  <arg name="knowledge" default="true"
       doc="BITE.py keeps the robot's knowledge base in its own process (the services and topics of KnowledgeBase.py, under the same names); false starts KnowledgeBase.py as a node of its own"/>
  <arg name="output" default="screen"/>
  <arg name="machine" default=""
       doc="the roslaunch machine (a machine tag of the top launch file) this robot's nodes run on; empty: this one. BITE.py starts the robot's behaviour processes where it runs"/>
  <arg name="transport" default=""
       doc="the team channel: topic (the ROS team topic) or udp (datagrams to each teammate); empty: /bite/transport, else topic"/>
  <arg name="roster" default=""
       doc="with transport udp and a master per robot: a file of 'robot: host:port' lines, one per robot of the team; empty: addresses are announced on the master"/>
  <arg name="respawn" default="false"
       doc="start BITE.py (and KnowledgeBase.py, with knowledge:=false) again when it dies: the robot rejoins the team where the team is, its knowledge base is caught up"/>

  <param name="/bite/time_scale" value="$(arg time_scale)"/>

  <group ns="$(arg robot)">
    <node unless="$(arg knowledge)" name="knowledge_base" pkg="bite" type="KnowledgeBase.py"
          machine="$(arg machine)" respawn="$(arg respawn)" args="$(arg package) $(arg robot) $(arg team)" output="log">
      <param if="$(eval arg('transport') != '')" name="transport" value="$(arg transport)"/>
      <param if="$(eval arg('roster') != '')" name="roster" value="$(arg roster)"/>
    </node>
    <node name="bite" pkg="bite" type="BITE.py" machine="$(arg machine)" respawn="$(arg respawn)"
          args="$(arg package) $(arg robot) $(arg team)" output="$(arg output)">
      <param name="serve_standard_methods" value="$(arg services)"/>
      <param name="serve_knowledge" value="$(arg knowledge)"/>
      <param if="$(eval arg('transport') != '')" name="transport" value="$(arg transport)"/>
      <param if="$(eval arg('roster') != '')" name="roster" value="$(arg roster)"/>
    </node>
  </group>
</launch>
