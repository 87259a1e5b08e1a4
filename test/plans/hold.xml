<?xml version="1.0"?>
<!-- Every robot runs Patrol (which depends on EnemyFound) until Done. -->
<data>
  <nodes>
    <node nodeName="hold">
      <behaviorName>Patrol</behaviorName>
      <termCond>Done</termCond>
    </node>
  </nodes>
</data>
