#!/usr/bin/env python3
"""The package's own vote service, as the original's: Vote.py <robot>, at /bite/<robot>/vote."""
import sys

import rospy
from bite.srv import GetKnowledge, Vote, VoteResponse

robot = rospy.myargv(sys.argv)[1]
rospy.init_node('bite_%s_vote_node' % robot)
rospy.wait_for_service('/bite/%s/get_knowledge' % robot)
rospy.Service('/bite/%s/vote' % robot, Vote, lambda req: VoteResponse(req.nodes[0], ''))
rospy.spin()
