// wb_can_log_fixture DIR: runs the truck catalog's CanBus over a few seconds of a truth ramp (no sensor noise, with
// jitter) and writes DIR/bus.log (candump -L), DIR/bus.asc (Vector ASC), DIR/bus.dbc and DIR/expected.csv
// (t_s,id_hex,data_hex,wheel_speed_kmh; the speed only on CCVS1 rows), for
// check_log_with_python_can.py to compare against python-can and canmatrix.

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "bus_test_support.hpp"
#include "can/asc_log.hpp"
#include "can/candump_log.hpp"
#include "can/dbc_writer.hpp"
#include "can/can_bus.hpp"
#include "core/units.hpp"

namespace {

constexpr double kDurationS = 4.0;
constexpr double kTickS = 0.01;
constexpr double kReferenceTorqueNm = 2000.0;
constexpr std::uint64_t kSeed = 2024;
constexpr double kJitterFraction = 0.2;

std::ofstream open(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: wb_can_log_fixture DIR\n";
    return 2;
  }
  try {
    const std::string dir = argv[1];
    const wb::SensorOptions sensors = wb::test::noise_free();
    wb::BusOptions options = wb::test::truck_bus_options();
    for (wb::MessageTiming& t : options.messages) t.jitter_s = kJitterFraction * t.period_s;
    wb::CanBus bus = wb::test::truck_bus(options, sensors, kReferenceTorqueNm, kSeed);
    const auto frames = wb::test::run_bus(bus, kDurationS, kTickS);

    std::ofstream log = open(dir + "/bus.log");
    wb::CandumpWriter writer(log);
    for (const wb::CanFrame& f : frames) writer.write(f);
    std::ofstream asc = open(dir + "/bus.asc");
    {
      wb::AscWriter asc_writer(asc);
      for (const wb::CanFrame& f : frames) asc_writer.write(f);
    }

    std::ofstream dbc = open(dir + "/bus.dbc");
    wb::write_dbc(dbc, wb::test::truck_catalog());

    std::ofstream csv = open(dir + "/expected.csv");
    csv << "t_s,id_hex,data_hex,wheel_speed_kmh\n";
    const std::uint32_t ccvs1 = wb::test::truck_catalog().messages()[wb::test::message_index("ccvs1")].can_id;
    char row[128];
    for (const wb::CanFrame& f : frames) {
      std::snprintf(row, sizeof row, "%.9f,%08X,", f.t_s, f.id);
      csv << row;
      for (std::size_t i = 0; i < f.dlc; ++i) {
        std::snprintf(row, sizeof row, "%02X", f.data[i]);
        csv << row;
      }
      csv << ',';
      if (f.id == ccvs1) {
        std::snprintf(row, sizeof row, "%.9f",
                      wb::test::ramp_truth(f.t_s).speed_mps / wb::kKmhToMps);
        csv << row;
      }
      csv << '\n';
    }
    if (!log || !asc || !dbc || !csv) throw std::runtime_error("write failed in " + dir);
    std::cout << "wrote " << frames.size() << " frames to " << dir << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "wb_can_log_fixture: " << e.what() << "\n";
    return 3;
  }
}
