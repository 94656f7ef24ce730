wb_library(wb_driveline SOURCES diesel_engine.cpp electric_motor.cpp accessory_load.cpp gearbox.cpp driveline.cpp DEPS wb_core)
