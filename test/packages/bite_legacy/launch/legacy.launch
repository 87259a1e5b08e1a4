<!-- The original BITE's way: every robot's nodes in the root namespace, named after the
     robot, the robot only in args; the package's own Allocate.py and Vote.py. -->
<launch>
  <node name="bite_r0_allocate_node" pkg="bite_legacy" type="Allocate.py" args="r0" output="log"/>
  <node name="bite_r0_vote_node" pkg="bite_legacy" type="Vote.py" args="r0" output="log"/>
  <node name="bite_r0_knowledgebase_node" pkg="bite" type="KnowledgeBase.py" args="bite_legacy r0" output="log"/>
  <node name="bite_r0_main_node" pkg="bite" type="BITE.py" args="bite_legacy r0 r0,r1,r2" output="log"/>
  <node name="bite_r1_allocate_node" pkg="bite_legacy" type="Allocate.py" args="r1" output="log"/>
  <node name="bite_r1_vote_node" pkg="bite_legacy" type="Vote.py" args="r1" output="log"/>
  <node name="bite_r1_knowledgebase_node" pkg="bite" type="KnowledgeBase.py" args="bite_legacy r1" output="log"/>
  <node name="bite_r1_main_node" pkg="bite" type="BITE.py" args="bite_legacy r1 r0,r1,r2" output="log"/>
  <node name="bite_r2_allocate_node" pkg="bite_legacy" type="Allocate.py" args="r2" output="log"/>
  <node name="bite_r2_vote_node" pkg="bite_legacy" type="Vote.py" args="r2" output="log"/>
  <node name="bite_r2_knowledgebase_node" pkg="bite" type="KnowledgeBase.py" args="bite_legacy r2" output="log"/>
  <node name="bite_r2_main_node" pkg="bite" type="BITE.py" args="bite_legacy r2 r0,r1,r2" output="log"/>
</launch>
