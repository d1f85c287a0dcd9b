# The ROS 2 bag tests write their .db3 files through sqlite3.
find_package(SQLite3 REQUIRED)
tsp_add_test(io_test
  SOURCES position_log_reader_test.cpp csv_reader_test.cpp csv_writer_test.cpp
          config_reader_test.cpp log_formats_test.cpp atomic_output_test.cpp
          ulog_test.cpp text_formats_test.cpp rosbag2_test.cpp geodetic_test.cpp
  LIBS tsp::io SQLite::SQLite3)

# The ROS 1 bag tests write their bags with rosbag::Bag: C++17, as the reader
# (ROS 1's message headers do not compile as C++20).
tsp_add_test(rosbag1_test
  SOURCES rosbag1_test.cpp
  LIBS tsp::io tsp::ros1)
set_target_properties(rosbag1_test PROPERTIES CXX_STANDARD 17)
