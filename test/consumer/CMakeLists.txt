# A downstream project that uses the installed package (find_package), as a PCL user would.
cmake_minimum_required(VERSION 3.16)
project(pcl_simplex_consumer LANGUAGES CXX)
find_package(pcl_simplex REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_simplex::pcl_simplex)
