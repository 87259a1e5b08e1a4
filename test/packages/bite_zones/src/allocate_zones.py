#!/usr/bin/env python3
"""allocate_zones: the last robot by name guards alone; the others pick together, each
searching its own zone (zone-0, zone-1, ...), as the README's custom service does.

With the private parameter ~inconsistent true the service has a bug: the pickers take
the guard along into pick (newTeam is the whole team), while the guard's own answer
sends it to guard alone. bite names that disagreement; the mission still ends.
"""
import rospy
from bite.srv import Allocate, AllocateResponse


def handle(request):
    team = sorted(request.currentTeam)       # every robot must compute the same split
    me = rospy.get_param("~robot")
    pick, guard = request.nodes[0], request.nodes[-1]
    if me == team[-1]:
        return AllocateResponse(node=guard, newTeam=[me], params="gate")
    pickers = team if rospy.get_param("~inconsistent", False) else team[:-1]
    return AllocateResponse(node=pick, newTeam=pickers, params=f"zone-{team.index(me)}")


rospy.init_node("allocate_zones")
rospy.Service("allocate_zones", Allocate, handle)   # relative: /<robot>/allocate_zones
rospy.spin()
