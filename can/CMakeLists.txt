wb_library(wb_can
  SOURCES
    message_catalog.cpp
    j1939_codec.cpp
    j1939_transport.cpp
    can_frame_timing.cpp
    sensors.cpp
    can_bus.cpp
    can_decoder.cpp
    dbc_writer.cpp
    dbc_reader.cpp
    signal_table.cpp
    candump_log.cpp
    log_reader.cpp
    asc_log.cpp
    log_file.cpp
  DEPS wb_core fmt::fmt)
