# A program outside the mrmp tree that uses the installed package the way a
# robot's software would: find_package(mrmp), then mrmp::client.
cmake_minimum_required(VERSION 3.22)
project(mrmp_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mrmp 0.1 REQUIRED)
add_executable(consumer_robot robot.cpp)
target_link_libraries(consumer_robot PRIVATE mrmp::client)
