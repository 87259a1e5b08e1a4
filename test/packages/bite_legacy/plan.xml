<data>
  <nodes>
    <node nodeName="start">
      <behaviorName>Start</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <voteMethod>vote</voteMethod>
      <termCond>Counted</termCond>
    </node>
    <node nodeName="count">
      <behaviorName>Count</behaviorName>
      <allocateMethod></allocateMethod>
      <voteMethod></voteMethod>
    </node>
    <node nodeName="split">
      <behaviorName>Split</behaviorName>
      <allocateMethod>allocate_half</allocateMethod>
      <voteMethod></voteMethod>
      <preCond>Counted</preCond>
      <termCond>SideDone</termCond>
    </node>
    <node nodeName="side">
      <behaviorName>Side</behaviorName>
      <allocateMethod></allocateMethod>
      <voteMethod></voteMethod>
    </node>
  </nodes>
  <heirarchicalEdges>
    <heirarchicalEdge from="start" to="count"/>
    <heirarchicalEdge from="split" to="side"/>
  </heirarchicalEdges>
  <sequentialEdges>
    <sequentialEdge from="start" to="split"/>
  </sequentialEdges>
</data>
