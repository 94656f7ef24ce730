# An estimator written outside weighbridge, built against the installed library:
#   cmake --install build --prefix /opt/weighbridge
#   cmake -S examples/custom_estimator -B build-example -DCMAKE_PREFIX_PATH=/opt/weighbridge && cmake --build build-example
#   build-example/custom_estimator examples/custom_estimator/flat_truck.toml
cmake_minimum_required(VERSION 3.24)
project(custom_estimator LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(weighbridge 0.1 REQUIRED)

add_executable(custom_estimator flat_road_mass.cpp main.cpp)
target_link_libraries(custom_estimator PRIVATE weighbridge::wb_scenarios)
