wb_library(wb_montecarlo SOURCES study.cpp study_tables.cpp study_directory.cpp DEPS wb_scenarios TBB::tbb fmt::fmt nlohmann_json::nlohmann_json)
