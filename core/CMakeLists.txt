wb_library(wb_core SOURCES error.cpp random_stream.cpp signal_snapshot.cpp linear_table.cpp truth_sample.cpp parameter_check.cpp staged_directory.cpp staged_file.cpp interrupt.cpp text_excerpt.cpp)
