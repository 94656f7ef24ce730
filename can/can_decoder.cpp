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
  for (std::size_t i = 0; i < kSignalCount; ++i) {
    const int p = source_address[i];
    require_input(valid_preference(p), "decoder source address of signal '" +
                                           std::string(signal_name(static_cast<SignalId>(i))) + "' is " +
                                           std::to_string(p) + "; expected an SA 0..253, any, or the catalog's sender");
  }
}

CanDecoder::CanDecoder(const MessageCatalog& catalog, const DecoderOptions& options)
    : catalog_(catalog), options_(options) {
  options_.validate();
  if (!catalog_.j1939()) {
    for (std::size_t i = 0; i < kSignalCount; ++i) {
      require_input(options_.source_address[i] == DecoderOptions::kCatalogSender,
                    "decoder source address of signal '" + std::string(signal_name(static_cast<SignalId>(i))) +
                        "': catalog '" + catalog_.name() + "' is not J1939 and has no source addresses");
    }
  }
  for (const MessageSpec& m : catalog_.messages()) {
    for (const SignalSpec& s : m.signals) {
      WB_CHECK(s.id < SignalId::kCount, "catalog signal '" + s.name + "' feeds no decoded signal");
    }
  }
  last_valid_sa_.fill(kNoSource);
}

bool CanDecoder::accepts(const MessageSpec& message, const SignalSpec& signal, int sa, bool valid) const {
  int preferred = options_.preference(signal.id);
  if (preferred == DecoderOptions::kCatalogSender) preferred = static_cast<int>(message.can_id & kSourceAddressMask);
  if (preferred != DecoderOptions::kAnySender) return sa == preferred;
  const int current = current_source(signal.id);
  return valid || current == kNoSource || current == sa;
}

void CanDecoder::decode(const CanFrame& frame, SignalSnapshot& out) {
  const std::size_t m = catalog_.find(frame.id, frame.extended);
  if (m == MessageCatalog::kNone) {
    ++unknown_frames_;
    return;
  }
  const MessageSpec& message = catalog_.messages()[m];
  const int sa = catalog_.j1939() ? static_cast<int>(frame.id & kSourceAddressMask) : kNoSource;
  bool stored = false;
  bool refused = false;
  for (const SignalSpec& signal : message.signals) {
    if (signal.start_bit + signal.bit_length > kByteBits * frame.dlc) continue;
    const double physical = decode_raw(signal, unpack_bits(frame.data, signal.start_bit, signal.bit_length));
    const bool valid = !std::isnan(physical);
    if (catalog_.j1939()) {
      if (!accepts(message, signal, sa, valid)) {
        ++ignored_values_[static_cast<std::size_t>(signal.id)];
        refused = true;
        continue;
      }
      if (valid) last_valid_sa_[static_cast<std::size_t>(signal.id)] = sa;
    }
    out.set(signal.id, physical * signal.to_si, frame.t_s);
    stored = true;
  }
  if (refused && !stored) ++other_source_frames_;
}

}  // namespace wb
