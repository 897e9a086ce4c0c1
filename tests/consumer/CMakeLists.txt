# Minimal downstream project: proves an installed saltus is usable via find_package.
#   -DCORE_ONLY=ON: find_package(saltus COMPONENTS core) and saltus::core alone (core_main.cpp).
#   -DEXPECT_LIBRARY_TYPE=SHARED_LIBRARY|STATIC_LIBRARY: the kind of saltus::saltus installed.
cmake_minimum_required(VERSION 3.22)
project(saltus_consumer LANGUAGES CXX)

option(CORE_ONLY "Use the header-only saltus::core alone" OFF)

if(CORE_ONLY)
  find_package(saltus REQUIRED COMPONENTS core)
  if(TARGET saltus::saltus)
    message(FATAL_ERROR "find_package(saltus COMPONENTS core) defined saltus::saltus")
  endif()
  add_executable(app core_main.cpp)
  target_link_libraries(app PRIVATE saltus::core)
else()
  find_package(saltus REQUIRED)
  if(EXPECT_LIBRARY_TYPE)
    get_target_property(type saltus::saltus TYPE)
    if(NOT type STREQUAL EXPECT_LIBRARY_TYPE)
      message(FATAL_ERROR "saltus::saltus is a ${type}, not a ${EXPECT_LIBRARY_TYPE}")
    endif()
  endif()
  add_executable(app main.cpp)
  target_link_libraries(app PRIVATE saltus::saltus)
endif()
