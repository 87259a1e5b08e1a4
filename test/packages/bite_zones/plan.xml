<data>
  <nodes>
    <node nodeName="mission">
      <behaviorName>Mission</behaviorName>
      <allocateMethod>allocate_zones</allocateMethod>
      <voteMethod></voteMethod>
      <termCond>MissionDone</termCond>
    </node>
    <node nodeName="pick">
      <behaviorName>Pick</behaviorName>
      <allocateMethod>allocate_all</allocateMethod>
      <voteMethod></voteMethod>
      <termCond>ZonesSearched</termCond>
    </node>
    <node nodeName="guard">
      <behaviorName>Guard</behaviorName>
      <allocateMethod></allocateMethod>
      <voteMethod></voteMethod>
    </node>
    <node nodeName="search">
      <behaviorName>Search</behaviorName>
      <allocateMethod></allocateMethod>
      <voteMethod></voteMethod>
    </node>
  </nodes>
  <heirarchicalEdges>
    <heirarchicalEdge from="mission" to="pick"/>
    <heirarchicalEdge from="mission" to="guard"/>
    <heirarchicalEdge from="pick" to="search"/>
  </heirarchicalEdges>
  <sequentialEdges>
  </sequentialEdges>
</data>
