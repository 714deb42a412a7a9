# A project outside clamber's tree that uses its installed CMake package.
cmake_minimum_required(VERSION 3.20)
project(clamber_outside_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(clamber 0.1 REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE clamber::core)
