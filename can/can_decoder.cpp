#include "can/can_decoder.hpp"

#include <cmath>
#include <string>

#include "can/j1939_codec.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr int kByteBits = 8;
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
      decode_payload(catalog_.messages()[m], reassembled_.source_address, reassembled_.data.data(),
                     reassembled_.data.size(), reassembled_.t_s, out);
      return;
    }
  }
  const std::size_t m = catalog_.find(frame.id, frame.extended);
  if (m == MessageCatalog::kNone) {
    ++unknown_frames_;
    return;
  }
  const int sa = catalog_.j1939() ? static_cast<int>(frame.id & kSourceAddressMask) : kNoSource;
  decode_payload(catalog_.messages()[m], sa, frame.data.data(), frame.dlc, frame.t_s, out);
}

void CanDecoder::decode_payload(const MessageSpec& message, int sa, const std::uint8_t* data, std::size_t size,
                                double t_s, SignalSnapshot& out) {
  bool stored = false;
  bool refused = false;
  for (const SignalSpec& signal : message.signals) {
    if (signal.index == SignalSet::kAbsent) continue;  // a field no estimator reads
    if (static_cast<std::size_t>(signal.start_bit + signal.bit_length) > kByteBits * size) continue;
    const double physical = decode_raw(signal, unpack_bits(data, size, signal.start_bit, signal.bit_length));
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
