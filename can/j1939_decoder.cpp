#include "can/j1939_decoder.hpp"

#include "can/j1939_catalog.hpp"
#include "can/j1939_codec.hpp"

namespace wb {

namespace {

constexpr int kByteBits = 8;

}  // namespace

void J1939Decoder::decode(const CanFrame& frame, SignalSnapshot& out) {
  const std::size_t m = frame.extended ? find_message(pgn_of_can_id(frame.id)) : kMessageCount;
  if (m == kMessageCount) {
    ++unknown_frames_;
    return;
  }
  const MessageSpec& message = j1939_messages()[m];
  for (std::size_t i = 0; i < message.signal_count; ++i) {
    const SignalSpec& signal = message.signals[i];
    if (signal.start_bit + signal.bit_length > kByteBits * frame.dlc) continue;
    const double physical =
        decode_raw(signal, unpack_bits(frame.data, signal.start_bit, signal.bit_length));
    out.set(signal.id, physical * signal.to_si, frame.t_s);
  }
}

}  // namespace wb
