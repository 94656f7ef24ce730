#include "can/dbc_writer.hpp"

#include <fmt/format.h>

#include <string_view>
#include <vector>

#include "can/j1939_catalog.hpp"
#include "can/j1939_codec.hpp"

namespace wb {

namespace {

constexpr std::uint32_t kDbcExtendedFlag = 0x80000000u;
constexpr int kJ1939PgFrameFormat = 3;  // index of "J1939PG" in the VFrameFormat enum below
constexpr double kMsPerS = 1000.0;
constexpr std::string_view kNoReceiver = "Vector__XXX";
constexpr int kClassicDlc = 8;

std::uint32_t dbc_id(const MessageSpec& message) { return j1939_can_id(message) | kDbcExtendedFlag; }

bool is_state(const SignalSpec& signal) { return !signal.state_names[0].empty(); }

std::vector<std::string_view> nodes() {
  std::vector<std::string_view> out;
  for (const MessageSpec& message : j1939_messages()) {
    bool known = false;
    for (const std::string_view node : out) known = known || node == message.transmitter;
    if (!known) out.push_back(message.transmitter);
  }
  return out;
}

}  // namespace

void write_dbc(std::ostream& out) {
  out << "VERSION \"weighbridge J1939\"\n\n"
         "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\tVAL_TABLE_\n\n"
         "BS_:\n\nBU_:";
  for (const std::string_view node : nodes()) out << ' ' << node;
  out << "\n\n";

  for (const MessageSpec& message : j1939_messages()) {
    out << fmt::format("BO_ {} {}: {} {}\n", dbc_id(message), message.name, kClassicDlc,
                       message.transmitter);
    for (std::size_t i = 0; i < message.signal_count; ++i) {
      const SignalSpec& s = message.signals[i];
      out << fmt::format(" SG_ {} : {}|{}@1+ ({},{}) [{}|{}] \"{}\" {}\n", s.name, s.start_bit,
                         s.bit_length, s.factor, s.offset, s.min, s.max, s.unit, kNoReceiver);
    }
    out << '\n';
  }

  for (const MessageSpec& message : j1939_messages()) {
    out << fmt::format("CM_ BO_ {} \"{}, PGN {}\";\n", dbc_id(message), message.description,
                       message.pgn);
    for (std::size_t i = 0; i < message.signal_count; ++i) {
      const SignalSpec& s = message.signals[i];
      out << fmt::format("CM_ SG_ {} {} \"SPN {}\";\n", dbc_id(message), s.name, s.spn);
    }
  }

  out << "BA_DEF_ \"ProtocolType\" STRING ;\n"
         "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
         "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\";\n"
         "BA_DEF_ SG_ \"SPN\" INT 0 524287;\n"
         "BA_DEF_DEF_ \"ProtocolType\" \"\";\n"
         "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n"
         "BA_DEF_DEF_ \"VFrameFormat\" \"J1939PG\";\n"
         "BA_DEF_DEF_ \"SPN\" 0;\n"
         "BA_ \"ProtocolType\" \"J1939\";\n";
  for (const MessageSpec& message : j1939_messages()) {
    out << fmt::format("BA_ \"GenMsgCycleTime\" BO_ {} {};\n", dbc_id(message),
                       static_cast<int>(message.period_s * kMsPerS + 0.5));
    out << fmt::format("BA_ \"VFrameFormat\" BO_ {} {};\n", dbc_id(message), kJ1939PgFrameFormat);
    for (std::size_t i = 0; i < message.signal_count; ++i) {
      const SignalSpec& s = message.signals[i];
      out << fmt::format("BA_ \"SPN\" SG_ {} {} {};\n", dbc_id(message), s.name, s.spn);
    }
  }

  for (const MessageSpec& message : j1939_messages()) {
    for (std::size_t i = 0; i < message.signal_count; ++i) {
      const SignalSpec& s = message.signals[i];
      if (!is_state(s)) continue;
      out << fmt::format("VAL_ {} {} 0 \"{}\" 1 \"{}\" {} \"Error\" {} \"NotAvailable\" ;\n",
                         dbc_id(message), s.name, s.state_names[0], s.state_names[1],
                         raw_error(s.bit_length), raw_not_available(s.bit_length));
    }
  }
}

}  // namespace wb
