cmake_minimum_required(VERSION 3.0.2)
project(bite)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

catkin_python_setup()

add_message_files(FILES
  Fact.msg
  TeamMessage.msg
  Event.msg
  StackEntry.msg
  Status.msg
  Counters.msg
  Delivery.msg
  FactList.msg
)
add_service_files(FILES
  Allocate.srv
  Vote.srv
  GetKnowledge.srv
  Attach.srv
  Update.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)

catkin_install_python(PROGRAMS
  src/BITE.py
  src/KnowledgeBase.py
  src/BehaviorLauncher.py
  src/Allocate.py
  src/Vote.py
  scripts/bite_check
  scripts/bite_sim
  scripts/bite_mission
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(FILES plan.xml dependencies.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()
