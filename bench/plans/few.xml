<?xml version="1.0"?>
<!-- Benchmark plan: a key that matters to few robots. robot1 writes `Sighting` (Writer);
     of the other seven, the first of each half runs Watcher, whose behaviour depends on
     `Sighting` (few-dependencies.xml); no condition names it. With 8 robots: robot1
     writes, robot2 and robot5 watch, five robots idle under Patrol. Ends on Finished. -->
<data>
  <nodes>
    <node nodeName="few">
      <behaviorName>Patrol</behaviorName>
      <allocateMethod>allocate_separate</allocateMethod>
      <termCond>Finished</termCond>
    </node>
    <node nodeName="write">
      <behaviorName>Writer</behaviorName>
    </node>
    <node nodeName="rest">
      <behaviorName>Patrol</behaviorName>
      <allocateMethod>allocate_half</allocateMethod>
    </node>
    <node nodeName="group">
      <behaviorName>Patrol</behaviorName>
      <allocateMethod>allocate_separate</allocateMethod>
    </node>
    <node nodeName="watch">
      <behaviorName>Watcher</behaviorName>
    </node>
    <node nodeName="idle">
      <behaviorName>Patrol</behaviorName>
    </node>
  </nodes>
  <hierarchicalEdges>
    <hierarchicalEdge from="few" to="write"/>
    <hierarchicalEdge from="few" to="rest"/>
    <hierarchicalEdge from="rest" to="group"/>
    <hierarchicalEdge from="group" to="watch"/>
    <hierarchicalEdge from="group" to="idle"/>
  </hierarchicalEdges>
  <sequentialEdges>
  </sequentialEdges>
</data>
