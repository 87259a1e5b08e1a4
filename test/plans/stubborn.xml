<?xml version="1.0"?>
<!-- A mission whose only child never ends when stopped; the root ends it after a few seconds. -->
<data>
  <nodes>
    <node nodeName="mission">
      <behaviorName>Finish</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <termCond>Done</termCond>
    </node>
    <node nodeName="stubborn">
      <behaviorName>Stubborn</behaviorName>
    </node>
  </nodes>
  <hierarchicalEdges>
    <hierarchicalEdge from="mission" to="stubborn"/>
  </hierarchicalEdges>
</data>
