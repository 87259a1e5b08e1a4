"""The link between robots and to the master: the team channel (`channel`), the sending
thread (`writer`), socket options (`sockets`), connections rospy does not make again
(`team_links`, `reregister`), the master's presence (`master_watch`) and the counters."""
