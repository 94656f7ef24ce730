#include "can/dbc_writer.hpp"

#include <fmt/format.h>

#include <string_view>
#include <vector>

#include "can/j1939_codec.hpp"

namespace wb {

namespace {

constexpr std::uint32_t kDbcExtendedFlag = 0x80000000u;
constexpr int kStandardFrameFormat = 0;  // "StandardCAN" in the VFrameFormat enum below
constexpr int kJ1939PgFrameFormat = 3;   // "J1939PG"
constexpr double kMsPerS = 1000.0;
constexpr std::string_view kNoReceiver = "Vector__XXX";
constexpr int kClassicDlc = 8;

std::uint32_t dbc_id(const MessageSpec& message) { return message.extended ? message.can_id | kDbcExtendedFlag : message.can_id; }

bool is_state(const SignalSpec& signal) { return !signal.state_names[0].empty(); }

std::vector<std::string> nodes(const MessageCatalog& catalog) {
  std::vector<std::string> out;
  for (const MessageSpec& message : catalog.messages()) {
    bool known = false;
    for (const std::string& node : out) known = known || node == message.transmitter;
    if (!known) out.push_back(message.transmitter);
  }
  return out;
}

}  // namespace

void write_dbc(std::ostream& out, const MessageCatalog& catalog) {
  out << fmt::format("VERSION \"weighbridge {}\"\n\n", catalog.name())
      << "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\tVAL_TABLE_\n\n"
         "BS_:\n\nBU_:";
  for (const std::string& node : nodes(catalog)) out << ' ' << node;
  out << "\n\n";

  for (const MessageSpec& message : catalog.messages()) {
    // A multi-packet message is listed at its full length, as J1939 DBCs do (its frames are TP.CM/TP.DT).
    out << fmt::format("BO_ {} {}: {} {}\n", dbc_id(message), message.name, message.multi_packet() ? message.size_bytes : std::size_t{kClassicDlc}, message.transmitter);
    for (const SignalSpec& s : message.signals) {
      out << fmt::format(" SG_ {} : {}|{}@1{} ({},{}) [{}|{}] \"{}\" {}\n", s.name, s.start_bit, s.bit_length,
                         s.is_signed ? '-' : '+', s.factor, s.offset, s.min, s.max, s.unit, kNoReceiver);
    }
    out << '\n';
  }

  for (const MessageSpec& message : catalog.messages()) {
    out << fmt::format("CM_ BO_ {} \"{}{}\";\n", dbc_id(message), message.description,
                       catalog.j1939() ? fmt::format(", PGN {}", message.pgn) : std::string());
    for (const SignalSpec& s : message.signals) {
      if (s.spn > 0) out << fmt::format("CM_ SG_ {} {} \"SPN {}\";\n", dbc_id(message), s.name, s.spn);
    }
  }

  out << "BA_DEF_ \"ProtocolType\" STRING ;\n"
         "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
         "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\";\n"
         "BA_DEF_ SG_ \"SPN\" INT 0 524287;\n"
         "BA_DEF_DEF_ \"ProtocolType\" \"\";\n"
         "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n"
      << fmt::format("BA_DEF_DEF_ \"VFrameFormat\" \"{}\";\n", catalog.j1939() ? "J1939PG" : "StandardCAN")
      << "BA_DEF_DEF_ \"SPN\" 0;\n"
      << fmt::format("BA_ \"ProtocolType\" \"{}\";\n", catalog.j1939() ? "J1939" : "");
  for (const MessageSpec& message : catalog.messages()) {
    out << fmt::format("BA_ \"GenMsgCycleTime\" BO_ {} {};\n", dbc_id(message), static_cast<int>(message.period_s * kMsPerS + 0.5));
    out << fmt::format("BA_ \"VFrameFormat\" BO_ {} {};\n", dbc_id(message),
                       catalog.j1939() ? kJ1939PgFrameFormat : kStandardFrameFormat);
    for (const SignalSpec& s : message.signals) {
      if (s.spn > 0) out << fmt::format("BA_ \"SPN\" SG_ {} {} {};\n", dbc_id(message), s.name, s.spn);
    }
  }

  // Value descriptions: a state signal's states, and for every J1939 signal its error and
  // not-available codes (raw values, as a DBC's VAL_ keys are).
  for (const MessageSpec& message : catalog.messages()) {
    for (const SignalSpec& s : message.signals) {
      const bool j1939 = s.coding == SignalCoding::kJ1939;
      if (!is_state(s) && !j1939) continue;
      out << fmt::format("VAL_ {} {}", dbc_id(message), s.name);
      if (is_state(s)) out << fmt::format(" 0 \"{}\" 1 \"{}\"", s.state_names[0], s.state_names[1]);
      if (j1939) {
        out << fmt::format(" {} \"Error\" {} \"NotAvailable\"", raw_error(s.bit_length), raw_not_available(s.bit_length));
      }
      out << " ;\n";
    }
  }
}

}  // namespace wb
