<?xml version="1.0"?>
<!-- One behaviour for the whole team, which cannot be imported. -->
<data>
  <nodes>
    <node nodeName="work">
      <behaviorName>Work</behaviorName>
      <termCond>Done</termCond>
    </node>
  </nodes>
  <hierarchicalEdges/>
</data>
