# A downstream project: it knows nothing about legged_nmpc but its installed package config.
cmake_minimum_required(VERSION 3.16)
project(legged_nmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(legged_nmpc REQUIRED)
# Recorded for the test driver: the package says whether it carries -march=native.
set(LEGGED_NMPC_CONSUMER_NATIVE ${legged_nmpc_NATIVE} CACHE BOOL "legged_nmpc_NATIVE as found")
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE legged_nmpc::core)
