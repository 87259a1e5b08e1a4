<?xml version="1.0"?>
<!-- Benchmark plan: the team alternates a and b (one vote per transition) under `bench`,
     until the harness sets Finished. The first robot of the team makes each termination
     fact and marks when it made it; every robot marks when its process entered run(). -->
<data>
  <nodes>
    <node nodeName="bench">
      <behaviorName>Patrol</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <termCond>Finished</termCond>
    </node>
    <node nodeName="a">
      <behaviorName>Toggler</behaviorName>
      <voteMethod>vote</voteMethod>
      <termCond>A</termCond>
    </node>
    <node nodeName="b">
      <behaviorName>Toggler</behaviorName>
      <voteMethod>vote</voteMethod>
      <preCond>A</preCond>
      <termCond>B</termCond>
    </node>
  </nodes>
  <hierarchicalEdges>
    <hierarchicalEdge from="bench" to="a"/>
  </hierarchicalEdges>
  <sequentialEdges>
    <sequentialEdge from="a" to="b"/>
    <sequentialEdge from="b" to="a"/>
  </sequentialEdges>
</data>
