#include "can/can_decoder.hpp"

#include "can/j1939_codec.hpp"

namespace wb {

namespace {

constexpr int kByteBits = 8;

}  // namespace

void CanDecoder::decode(const CanFrame& frame, SignalSnapshot& out) {
  const std::size_t m = catalog_.find(frame.id, frame.extended);
  if (m == MessageCatalog::kNone) {
    ++unknown_frames_;
    return;
  }
  for (const SignalSpec& signal : catalog_.messages()[m].signals) {
    if (signal.start_bit + signal.bit_length > kByteBits * frame.dlc) continue;
    const double physical = decode_raw(signal, unpack_bits(frame.data, signal.start_bit, signal.bit_length));
    out.set(signal.id, physical * signal.to_si, frame.t_s);
  }
}

}  // namespace wb
