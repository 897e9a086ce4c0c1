# Minimal downstream project: proves an installed saltus is usable via find_package.
cmake_minimum_required(VERSION 3.22)
project(saltus_consumer LANGUAGES CXX)

find_package(saltus REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE saltus::saltus)
