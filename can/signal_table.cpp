#include "can/signal_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>
#include <utility>

#include "can/can_decoder.hpp"
#include "can/j1939_codec.hpp"
#include "core/csv_field.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/text_excerpt.hpp"

namespace wb {
namespace {

constexpr std::uint32_t kSourceAddressMask = 0xFF;  // low byte of a 29-bit J1939 identifier
constexpr std::uint64_t kExtendedKey = std::uint64_t{1} << 32;
constexpr std::size_t kMaxNearNames = 5;

std::uint64_t id_key(std::uint32_t id, bool extended) { return id | (extended ? kExtendedKey : 0); }

std::string qualified_name(const MessageSpec& m, const SignalSpec& s) { return m.name + "." + s.name; }

// How a value prints: the VAL_ name of its raw value, NaN, or the shortest exact number.
std::string cell_text(const SignalSpec& s, std::uint64_t raw) {
  if (s.value_type == ValueType::kInteger && !s.value_names.empty()) {
    const bool fits = s.is_signed || raw <= static_cast<std::uint64_t>(INT64_MAX);
    const std::int64_t key = s.is_signed ? sign_extend(raw, s.bit_length) : static_cast<std::int64_t>(raw);
    const auto it = fits ? s.value_names.find(key) : s.value_names.end();
    if (it != s.value_names.end()) return it->second;
  }
  const double value = decode_raw(s, raw);
  return std::isnan(value) ? "NaN" : fmt::format("{}", value);
}

std::string lower_case(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Levenshtein distance, case-insensitive: how far a typed name is from a known one.
std::size_t edit_distance(std::string_view typed, std::string_view known) {
  const std::string a = lower_case(typed), b = lower_case(known);
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The catalog's names (signal and MESSAGE.SIGNAL) nearest to `typed`, for an error message.
std::string near_names(const MessageCatalog& catalog, const std::string& typed) {
  std::vector<std::pair<std::size_t, std::string>> ranked;
  for (const MessageSpec& m : catalog.messages()) {
    for (const SignalSpec& s : m.signals) {
      const std::string name = typed.find('.') == std::string::npos ? s.name : qualified_name(m, s);
      if (std::none_of(ranked.begin(), ranked.end(), [&](const auto& r) { return r.second == name; })) {
        ranked.emplace_back(edit_distance(typed, name), name);
      }
    }
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < ranked.size() && i < kMaxNearNames; ++i) names.push_back(ranked[i].second);
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

int parse_source_address(const std::string& text) {
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* first = text.data() + (hex ? 2 : 0);
  const char* last = text.data() + text.size();
  int sa = -1;
  const std::from_chars_result parsed = std::from_chars(first, last, sa, hex ? 16 : 10);
  if (parsed.ec != std::errc() || parsed.ptr != last || first == last || sa < 0 || sa > DecoderOptions::kMaxSourceAddress) {
    throw InputError("--source-address: expected a J1939 source address 0..253 (decimal or 0x hex), found " +
                     quoted_excerpt(text));
  }
  return sa;
}

SignalTable::SignalTable(const MessageCatalog& catalog, const std::vector<std::string>& selection, int source_address,
                         const std::string& dbc_path)
    : catalog_(catalog), source_address_(source_address), columns_of_message_(catalog.messages().size()) {
  require_input(source_address == kAnySource || catalog.j1939(),
                "--source-address: '" + dbc_path + "' is not a J1939 DBC (no BA_ \"ProtocolType\" \"J1939\" and no J1939PG "
                "message); its frames have no source address");
  const auto add = [&](std::size_t m, std::size_t s) {
    for (const Column& c : columns_) {
      if (c.message == m && c.signal == s) return;
    }
    columns_of_message_[m].push_back(columns_.size());
    columns_.push_back(Column{m, s, ""});
  };
  const std::vector<MessageSpec>& messages = catalog.messages();
  if (selection.empty()) {
    for (std::size_t m = 0; m < messages.size(); ++m) {
      for (std::size_t s = 0; s < messages[m].signals.size(); ++s) add(m, s);
    }
  }
  for (const std::string& name : selection) {
    bool found = false;
    for (std::size_t m = 0; m < messages.size(); ++m) {
      for (std::size_t s = 0; s < messages[m].signals.size(); ++s) {
        const SignalSpec& signal = messages[m].signals[s];
        if (name != signal.name && name != qualified_name(messages[m], signal)) continue;
        found = true;
        add(m, s);
      }
    }
    require_input(found, "--signals: '" + dbc_path + "' has no signal " + quoted_excerpt(name) +
                                                        "; the nearest are " + near_names(catalog, name));
  }
  for (std::size_t m = 0; m < messages.size(); ++m) message_by_id_.emplace(id_key(messages[m].can_id, messages[m].extended), m);
}

std::string SignalTable::header() const {
  std::string out = "t_s";
  for (const Column& c : columns_) {
    const SignalSpec& s = catalog_.messages()[c.message].signals[c.signal];
    const std::string name = qualified_name(catalog_.messages()[c.message], s);
    out += ',' + csv_field(s.unit.empty() ? name : name + " [" + s.unit + "]");
  }
  return out;
}

std::size_t SignalTable::message_of(const CanFrame& frame) const {
  const auto it = message_by_id_.find(id_key(frame.id, frame.extended));
  if (it != message_by_id_.end()) return it->second;
  return catalog_.j1939() ? catalog_.find(frame.id, frame.extended) : MessageCatalog::kNone;
}

bool SignalTable::decode(const CanFrame& frame) {
  if (source_address_ != kAnySource && (!frame.extended || static_cast<int>(frame.id & kSourceAddressMask) != source_address_)) {
    return false;
  }
  const std::size_t m = message_of(frame);
  if (m == MessageCatalog::kNone) return false;
  const MessageSpec& message = catalog_.messages()[m];
  bool carried = false;
  for (const std::size_t c : columns_of_message_[m]) {
    const SignalSpec& s = message.signals[columns_[c].signal];
    if (!frame_carries(frame, message, s)) continue;
    columns_[c].cell = csv_field(cell_text(s, unpack_signal(frame.data, s)));
    carried = true;
  }
  if (carried) t_s_ = frame.t_s;
  return carried;
}

std::string SignalTable::row() const {
  std::string out = fmt::format("{:.6f}", t_s_);
  for (const Column& c : columns_) out += ',' + c.cell;
  return out;
}

std::uint64_t write_signal_csv(FrameSource& source, SignalTable& table, std::ostream& out) {
  out << table.header() << '\n';
  std::uint64_t rows = 0;
  CanFrame frame;
  while (source.next(frame)) {
    check_interrupt();
    if (!table.decode(frame)) continue;
    out << table.row() << '\n';
    ++rows;
  }
  return rows;
}

}  // namespace wb
