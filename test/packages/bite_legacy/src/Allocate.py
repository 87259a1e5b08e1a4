#!/usr/bin/env python3
"""The package's own allocation services, as the original's: Allocate.py <robot>.

Advertised at the original's absolute names, /bite/<robot>/allocate_all and
/bite/<robot>/allocate_half, once the robot's knowledge base answers at
/bite/<robot>/get_knowledge."""
import sys

import rospy
from bite.srv import Allocate, AllocateResponse, GetKnowledge

robot = rospy.myargv(sys.argv)[1]


def allocate_all(req):
    return AllocateResponse(req.nodes[0], sorted(req.currentTeam), '')


def allocate_half(req):
    team = sorted(req.currentTeam)
    half = max(1, len(team) // 2)       # the original had len(team) / 2 (Python 2)
    if robot in team[:half]:
        return AllocateResponse(req.nodes[0], team[:half], 'left')
    return AllocateResponse(req.nodes[0], team[half:], 'right')


rospy.init_node('bite_%s_allocate_node' % robot)
rospy.wait_for_service('/bite/%s/get_knowledge' % robot)
know = rospy.ServiceProxy('/bite/%s/get_knowledge' % robot, GetKnowledge)
rospy.loginfo('%s allocates for team %s', robot, know('Team').value)
rospy.Service('/bite/%s/allocate_all' % robot, Allocate, allocate_all)
rospy.Service('/bite/%s/allocate_half' % robot, Allocate, allocate_half)
rospy.spin()
