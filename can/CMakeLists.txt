wb_library(wb_can
  SOURCES
    j1939_catalog.cpp
    j1939_codec.cpp
    sensors.cpp
    j1939_bus.cpp
    j1939_decoder.cpp
    dbc_writer.cpp
    candump_log.cpp
  DEPS wb_core fmt::fmt)
