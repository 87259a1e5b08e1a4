<?xml version="1.0"?>
<!-- A mission whose child names a behaviour nobody registered; the root ends it after a few seconds. -->
<data>
  <nodes>
    <node nodeName="mission">
      <behaviorName>Finish</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <termCond>Done</termCond>
    </node>
    <node nodeName="crasher">
      <behaviorName>Teleport</behaviorName>
    </node>
  </nodes>
  <hierarchicalEdges>
    <hierarchicalEdge from="mission" to="crasher"/>
  </hierarchicalEdges>
</data>
