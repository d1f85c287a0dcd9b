tsp_add_test(io_test
  SOURCES position_log_reader_test.cpp csv_reader_test.cpp csv_writer_test.cpp
          config_reader_test.cpp log_formats_test.cpp atomic_output_test.cpp
          ulog_test.cpp geodetic_test.cpp
  LIBS tsp::io)
