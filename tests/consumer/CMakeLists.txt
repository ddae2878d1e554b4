# A project that uses an installed wristlab: find_package(wristlab) and one inverse-dynamics
# torque. Built by tests/install/consumer.sh against a fresh install prefix.
cmake_minimum_required(VERSION 3.25)
project(wristlab_consumer LANGUAGES CXX)

find_package(wristlab 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wristlab::wristlab)
