wb_library(wb_road_profiles SOURCES road.cpp road_geometry.cpp road_profiles.cpp road_track.cpp surface.cpp DEPS wb_core)
