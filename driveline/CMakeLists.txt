wb_library(wb_driveline SOURCES engine.cpp gearbox.cpp driveline.cpp DEPS wb_core)
