tsp_add_test(io_test
  SOURCES position_log_reader_test.cpp csv_writer_test.cpp atomic_output_test.cpp
  LIBS tsp::io)
