# ROS 1 bags (rosbag1.cpp) through Debian's rosbag_storage and the ROS 1
# message headers, found by hand: rosbag_storage's catkin config pulls in
# pluginlib's ament config, which runs ament's Python at configure time.
# Built as C++17: the generated message headers use std::allocator<void>::rebind.
set(tsp_ros1_include_dirs)
foreach(header IN ITEMS rosbag/bag.h geometry_msgs/PoseStamped.h nav_msgs/Odometry.h
                        tf2_msgs/TFMessage.h)
  string(MAKE_C_IDENTIFIER "TSP_ROS1_${header}" var)
  find_path(${var} ${header} REQUIRED)
  list(APPEND tsp_ros1_include_dirs ${${var}})
endforeach()
# rosbag/bag.h's own includes, each in a folder of its name.
foreach(header IN ITEMS pluginlib/class_loader.hpp class_loader/class_loader.hpp
                        ament_index_cpp/get_package_prefix.hpp rcutils/types.h
                        rcpputils/filesystem_helper.hpp)
  string(MAKE_C_IDENTIFIER "TSP_ROS1_${header}" var)
  string(REGEX REPLACE "/.*" "" folder ${header})
  find_path(${var} ${header} PATH_SUFFIXES ${folder} REQUIRED)
  list(APPEND tsp_ros1_include_dirs ${${var}})
endforeach()
list(REMOVE_DUPLICATES tsp_ros1_include_dirs)
set(tsp_ros1_libraries)
foreach(lib IN ITEMS rosbag_storage roscpp_serialization rostime cpp_common console_bridge)
  find_library(TSP_ROS1_LIB_${lib} ${lib} REQUIRED)
  list(APPEND tsp_ros1_libraries ${TSP_ROS1_LIB_${lib}})
endforeach()
# ROS 1 as one target, for the reader and the tests that write bags.
add_library(tsp_ros1 INTERFACE)
target_include_directories(tsp_ros1 SYSTEM INTERFACE ${tsp_ros1_include_dirs})
target_link_libraries(tsp_ros1 INTERFACE ${tsp_ros1_libraries})
add_library(tsp::ros1 ALIAS tsp_ros1)
add_library(tsp_rosbag1 STATIC rosbag1.cpp)
set_target_properties(tsp_rosbag1 PROPERTIES CXX_STANDARD 17)
target_link_libraries(tsp_rosbag1 PUBLIC tsp::core PRIVATE tsp::ros1 tsp_warnings)

# ROS 2 bags' .db3 (rosbag2.cpp) through sqlite3.
find_package(SQLite3 REQUIRED)

add_library(tsp_io csv_reader.cpp csv_writer.cpp config_reader.cpp atomic_output.cpp
                   position_log_reader.cpp log_formats.cpp log_times.cpp read_file.cpp number_list.cpp
                   ulog.cpp rosbag.cpp rosbag2.cpp geodetic.cpp)
target_link_libraries(tsp_io PUBLIC tsp::core PRIVATE tsp_rosbag1 SQLite::SQLite3 tsp_warnings
                                                     PkgConfig::GeographicLib)
add_library(tsp::io ALIAS tsp_io)
