#include "can/can_decoder.hpp"

#include <cmath>
#include <string>

#include "can/j1939_codec.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr std::size_t kByteBits = 8;
constexpr std::uint32_t kSourceAddressMask = 0xFF;  // low byte of a 29-bit J1939 identifier
constexpr int kNoSource = -1;

bool valid_preference(int p) {
  return p == DecoderOptions::kCatalogSender || p == DecoderOptions::kAnySender ||
         (p >= 0 && p <= DecoderOptions::kMaxSourceAddress);
}

}  // namespace

void DecoderOptions::validate() const {
  const std::string expected = "; expected an SA 0..253, any, or the catalog's sender";
  require_input(valid_preference(default_preference),
                "decoder source address of every signal is " + std::to_string(default_preference) + expected);
  for (const auto& [name, p] : by_signal) {
    require_input(valid_preference(p), "decoder source address of signal '" + name + "' is " + std::to_string(p) + expected);
  }
}

CanDecoder::CanDecoder(const MessageCatalog& catalog, const DecoderOptions& options) : catalog_(catalog) {
  options.validate();
  const SignalSet& signals = catalog_.signals();
  for (std::size_t i = 0; i < signals.size(); ++i) {
    preference_.push_back(options.preference(signals.name(i)));
    require_input(catalog_.j1939() || preference_.back() == DecoderOptions::kCatalogSender,
                  "decoder source address of signal '" + signals.name(i) + "': catalog '" + catalog_.name() +
                      "' is not J1939 and has no source addresses");
  }
  ignored_values_.assign(signals.size(), 0);
  last_valid_sa_.assign(signals.size(), kNoSource);
}

bool CanDecoder::accepts(const MessageSpec& message, const SignalSpec& signal, int sa, bool valid) const {
  int preferred = preference_[signal.index];
  if (preferred == DecoderOptions::kCatalogSender) preferred = static_cast<int>(message.can_id & kSourceAddressMask);
  if (preferred != DecoderOptions::kAnySender) return sa == preferred;
  const int current = current_source(signal.index);
  return valid || current == kNoSource || current == sa;
}

void CanDecoder::decode(const CanFrame& frame, SignalSnapshot& out) {
  WB_CHECK(out.size() == catalog_.signals().size(), "a snapshot of another catalog's signals");
  if (catalog_.j1939()) {
    const BamReassembler::Result r = transport_.accept(frame, reassembled_);
    if (r == BamReassembler::Result::kConsumed) return;
    if (r == BamReassembler::Result::kComplete) {
      const std::size_t m = catalog_.find_pgn(reassembled_.pgn);
      if (m == MessageCatalog::kNone) {
        ++unknown_frames_;
        return;
      }
      // a multi-packet message: Intel fields of its long payload
      const std::vector<std::uint8_t>& payload = reassembled_.data;
      decode_fields(catalog_.messages()[m], reassembled_.source_address, reassembled_.t_s, out,
                    [&](const SignalSpec& signal, std::uint64_t& raw) {
                      if (static_cast<std::size_t>(signal.start_bit + signal.bit_length) > kByteBits * payload.size()) return false;
                      raw = unpack_bits(payload.data(), payload.size(), signal.start_bit, signal.bit_length);
                      return true;
                    });
      return;
    }
  }
  const std::size_t m = catalog_.find(frame.id, frame.extended);
  if (m == MessageCatalog::kNone) {
    ++unknown_frames_;
    return;
  }
  const int sa = catalog_.j1939() ? static_cast<int>(frame.id & kSourceAddressMask) : kNoSource;
  const MessageSpec& message = catalog_.messages()[m];
  decode_fields(message, sa, frame.t_s, out, [&](const SignalSpec& signal, std::uint64_t& raw) {
    if (!frame_carries(frame, message, signal)) return false;
    raw = unpack_signal(frame.data, signal);
    return true;
  });
}

template <class Read>
void CanDecoder::decode_fields(const MessageSpec& message, int sa, double t_s, SignalSnapshot& out, const Read& read) {
  bool stored = false;
  bool refused = false;
  for (const SignalSpec& signal : message.signals) {
    if (signal.index == SignalSet::kAbsent) continue;  // a field no estimator reads
    std::uint64_t raw = 0;
    if (!read(signal, raw)) continue;
    const double physical = decode_raw(signal, raw);
    const bool valid = !std::isnan(physical);
    if (catalog_.j1939()) {
      if (!accepts(message, signal, sa, valid)) {
        ++ignored_values_[signal.index];
        refused = true;
        continue;
      }
      if (valid) last_valid_sa_[signal.index] = sa;
    }
    out.set(signal.index, physical * signal.to_si, t_s);
    stored = true;
  }
  if (refused && !stored) ++other_source_frames_;
}

}  // namespace wb
