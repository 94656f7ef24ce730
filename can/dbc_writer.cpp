#include "can/dbc_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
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

std::uint32_t dbc_id(const MessageSpec& message) { return message.extended ? message.can_id | kDbcExtendedFlag : message.can_id; }

bool is_state(const SignalSpec& signal) { return !signal.state_names[0].empty(); }

std::vector<std::string> nodes(const MessageCatalog& catalog) {
  std::vector<std::string> out;
  const auto add = [&](const std::string& node) {
    if (!node.empty() && std::find(out.begin(), out.end(), node) == out.end()) out.push_back(node);
  };
  for (const MessageSpec& message : catalog.messages()) {
    add(message.transmitter);
    for (const SignalSpec& s : message.signals) {
      for (const std::string& r : s.receivers) add(r);
    }
  }
  return out;
}

std::string node_or_none(const std::string& node) { return node.empty() ? std::string(kNoReceiver) : node; }

// " M" for a multiplexor, " m<n>" for a multiplexed signal, "" otherwise.
std::string multiplex_indicator(const SignalSpec& s) {
  if (s.multiplexing == Multiplexing::kMultiplexor) return " M";
  if (s.multiplexing == Multiplexing::kMultiplexed) return fmt::format(" m{}", s.multiplexer_value);
  return "";
}

std::string receivers(const SignalSpec& s) {
  if (s.receivers.empty()) return std::string(kNoReceiver);
  std::string out;
  for (const std::string& r : s.receivers) out += (out.empty() ? "" : ",") + r;
  return out;
}

// Every name a raw value of the signal has: its states, a J1939 field's error and not-available
// codes, and a DBC's VAL_ names.
std::map<std::int64_t, std::string> value_names(const SignalSpec& s) {
  std::map<std::int64_t, std::string> names = s.value_names;
  if (is_state(s)) {
    names[0] = s.state_names[0];
    names[1] = s.state_names[1];
  }
  if (s.coding == SignalCoding::kJ1939) {
    names[static_cast<std::int64_t>(raw_error(s.bit_length))] = "Error";
    names[static_cast<std::int64_t>(raw_not_available(s.bit_length))] = "NotAvailable";
  }
  return names;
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
    out << fmt::format("BO_ {} {}: {} {}\n", dbc_id(message), message.name, message.size_bytes, node_or_none(message.transmitter));
    for (const SignalSpec& s : message.signals) {
      out << fmt::format(" SG_ {}{} : {}|{}@{}{} ({},{}) [{}|{}] \"{}\" {}\n", s.name, multiplex_indicator(s), s.start_bit,
                         s.bit_length, s.byte_order == ByteOrder::kIntel ? '1' : '0', s.is_signed ? '-' : '+', s.factor,
                         s.offset, s.min, s.max, s.unit, receivers(s));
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

  // Value descriptions, by raw value (as a DBC's VAL_ keys are); float signals' value types.
  for (const MessageSpec& message : catalog.messages()) {
    for (const SignalSpec& s : message.signals) {
      const std::map<std::int64_t, std::string> names = value_names(s);
      if (names.empty()) continue;
      out << fmt::format("VAL_ {} {}", dbc_id(message), s.name);
      for (const auto& [raw, name] : names) out << fmt::format(" {} \"{}\"", raw, name);
      out << " ;\n";
    }
  }
  for (const MessageSpec& message : catalog.messages()) {
    for (const SignalSpec& s : message.signals) {
      if (s.value_type != ValueType::kInteger) {
        out << fmt::format("SIG_VALTYPE_ {} {} : {};\n", dbc_id(message), s.name, s.value_type == ValueType::kFloat32 ? 1 : 2);
      }
    }
  }
}

}  // namespace wb
