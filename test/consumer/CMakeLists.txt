# A downstream project: it knows nothing about legged_nmpc but its installed package config.
cmake_minimum_required(VERSION 3.16)
project(legged_nmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(legged_nmpc REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE legged_nmpc::core)
