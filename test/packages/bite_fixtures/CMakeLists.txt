cmake_minimum_required(VERSION 3.0.2)
project(bite_fixtures)
find_package(catkin REQUIRED)
catkin_package()
