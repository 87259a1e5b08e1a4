cmake_minimum_required(VERSION 3.0.2)
project(bite)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

catkin_python_setup()

add_message_files(FILES
  Counters.msg
  Delivery.msg
  Event.msg
  Fact.msg
  FactList.msg
  StackEntry.msg
  Status.msg
  TeamMessage.msg
)
add_service_files(FILES
  Allocate.srv
  Attach.srv
  Broadcast.srv
  GetKnowledge.srv
  Update.srv
  Vote.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)

# The devel space puts test/packages (the packages bite's rostests run) on ROS_PACKAGE_PATH.
catkin_add_env_hooks(50.bite_test_packages SHELLS sh
  DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

# The tool names contain the project name (rosrun bite bite_check), which is not a
# literal project name.
#catkin_lint: ignore_once literal_project_name
catkin_install_python(PROGRAMS
  scripts/bite_check
  scripts/bite_create_pkg
  scripts/bite_explore
  scripts/bite_mission
  scripts/bite_monitor
  scripts/bite_port
  scripts/bite_report
  scripts/bite_sim
  scripts/mission_result.py
  src/Allocate.py
  src/BITE.py
  src/BehaviorLauncher.py
  src/KnowledgeBase.py
  src/StandardMethods.py
  src/Vote.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# The behaviours' own modules, next to the installed launcher, which imports them.
install(FILES src/BehaviorBase.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY src/sample
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(FILES dependencies.xml plan.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
# "launch/" (the folder's contents): the workspace that make build creates links the
# package's entries, and the install space must get the launch files, not a link.
install(DIRECTORY launch/
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # every rostest file, so catkin_make run_tests runs them all (make test runs them too,
  # with its own closing count); the ones of test/packages find them through the hook
  file(GLOB BITE_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/rostest/*.test)
  foreach(rostest_file ${BITE_ROSTESTS})
    add_rostest(${rostest_file})
  endforeach()
endif()
