#include "can/dbc_writer.hpp"

#include <catch2/catch.hpp>

#include <sstream>

#include "can/message_catalog.hpp"

namespace wb {
namespace {

TEST_CASE("DBC carries the catalog with extended ids and J1939 attributes", "[can][dbc]") {
  std::ostringstream out;
  write_dbc(out, message_catalog("j1939_truck"));
  const std::string dbc = out.str();
  const auto has = [&dbc](const std::string& line) {
    INFO(line);
    CHECK(dbc.find(line) != std::string::npos);
  };
  has("BU_: Engine Transmission Brakes\n");
  has("BO_ 2364539904 EEC1: 8 Engine\n");  // 0x0CF00400 | 0x80000000
  has(" SG_ EngineSpeed : 24|16@1+ (0.125,0) [0|8031.875] \"rpm\" Vector__XXX\n");
  has(" SG_ ActualEnginePercentTorque : 16|8@1+ (1,-125) [-125|125] \"%\" Vector__XXX\n");
  has("BO_ 2566844672 CCVS1: 8 Engine\n");  // 0x18FEF100 | 0x80000000
  has(" SG_ WheelBasedVehicleSpeed : 8|16@1+ (0.00390625,0) [0|250.99609375] \"km/h\" Vector__XXX\n");
  has(" SG_ BrakeSwitch : 28|2@1+ (1,0) [0|1] \"\" Vector__XXX\n");
  has("BO_ 2565866755 ETC2: 8 Transmission\n");  // 0x18F00503 | 0x80000000
  has("CM_ SG_ 2364539904 EngineSpeed \"SPN 190\";\n");
  has("BA_ \"GenMsgCycleTime\" BO_ 2364539904 20;\n");
  has("BA_ \"VFrameFormat\" BO_ 2566844672 3;\n");
  has("VAL_ 2566844672 BrakeSwitch 0 \"Released\" 1 \"Depressed\" 2 \"Error\" 3 \"NotAvailable\" ;\n");
  // Every J1939 signal names its raw error and not-available codes; the valid range stops below them.
  has("VAL_ 2364539904 EngineSpeed 65279 \"Error\" 65535 \"NotAvailable\" ;\n");
  has("VAL_ 2364539904 ActualEnginePercentTorque 254 \"Error\" 255 \"NotAvailable\" ;\n");
  has("VAL_ 2566844672 WheelBasedVehicleSpeed 65279 \"Error\" 65535 \"NotAvailable\" ;\n");
  has("VAL_ 2565866755 TransCurrentGear 254 \"Error\" 255 \"NotAvailable\" ;\n");
  const MessageCatalog& truck = message_catalog("j1939_truck");
  std::size_t signals = 0;
  for (const MessageSpec& m : truck.messages()) signals += m.signals.size();
  std::size_t tables = 0;
  for (std::size_t at = dbc.find("\nVAL_ "); at != std::string::npos; at = dbc.find("\nVAL_ ", at + 1)) ++tables;
  CHECK(tables == signals);
}

TEST_CASE("the shuttle's DBC has standard ids, signed fields and no J1939 attributes", "[can][dbc]") {
  std::ostringstream out;
  write_dbc(out, message_catalog("shuttle_ev"));
  const std::string dbc = out.str();
  const auto has = [&dbc](const std::string& line) {
    INFO(line);
    CHECK(dbc.find(line) != std::string::npos);
  };
  has("BO_ 272 INV1: 8 Inverter\n");  // 0x110, no extended flag
  has(" SG_ MotorTorque : 0|16@1- (0.1,0) [-3276.8|3276.7] \"Nm\" Vector__XXX\n");
  has(" SG_ WheelBasedSpeed : 0|16@1+ (0.01,0) [0|655.35] \"km/h\" Vector__XXX\n");
  has("BA_ \"GenMsgCycleTime\" BO_ 272 10;\n");
  has("BA_ \"VFrameFormat\" BO_ 272 0;\n");
  has("VAL_ 544 BrakePedalSwitch 0 \"Released\" 1 \"Depressed\" ;\n");
  CHECK(dbc.find("VAL_ 272 MotorTorque") == std::string::npos);  // plain fields: every raw value valid
  CHECK(dbc.find("NotAvailable") == std::string::npos);
  CHECK(dbc.find("CM_ SG_") == std::string::npos);  // no SPN comments or attributes: not J1939
  CHECK(dbc.find("BA_ \"SPN\"") == std::string::npos);
}

}  // namespace
}  // namespace wb
