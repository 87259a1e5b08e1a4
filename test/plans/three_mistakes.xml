<?xml version="1.0"?>
<!-- Three mistakes: no allocateMethod on a parent, an empty preCond, an unknown node. -->
<data>
  <nodes>
    <node nodeName="mission">
      <behaviorName>Finish</behaviorName>
      <allocateMethod></allocateMethod>
    </node>
    <node nodeName="crasher">
      <behaviorName>Crash</behaviorName>
      <preCond></preCond>
    </node>
  </nodes>
  <hierarchicalEdges>
    <hierarchicalEdge from="mission" to="crasher"/>
    <hierarchicalEdge from="mission" to="cashier"/>
  </hierarchicalEdges>
</data>
