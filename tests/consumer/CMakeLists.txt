# A project of its own that uses an installed softdrone (tests/consumer_test.sh builds it).
cmake_minimum_required(VERSION 3.22)
project(softdrone_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(softdrone 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE softdrone::softdrone)
