#include "can/j1939_transport.hpp"

#include <algorithm>

#include "can/message_catalog.hpp"
#include "core/error.hpp"

namespace wb {

namespace {

constexpr std::uint8_t kUnusedByte = 0xFF;
constexpr std::uint32_t kSourceAddressMask = 0xFF;
constexpr int kByteBits = 8;

std::uint8_t byte_of(std::uint32_t value, int i) { return static_cast<std::uint8_t>(value >> (kByteBits * i)); }

}  // namespace

namespace j1939_tp {

std::uint32_t can_id(std::uint32_t pgn, std::uint8_t source_address) {
  // PDU1: the PS byte of the identifier is the destination, here the global address.
  return std::uint32_t{kPriority} << 26 | (pgn | kGlobalAddress) << 8 | source_address;
}

std::size_t packet_count(std::size_t size) { return (size + kBytesPerPacket - 1) / kBytesPerPacket; }

}  // namespace j1939_tp

std::vector<CanFrame> bam_frames(std::uint32_t pgn, std::uint8_t source_address, const std::vector<std::uint8_t>& data) {
  using namespace j1939_tp;
  WB_CHECK(data.size() >= kMinSize && data.size() <= kMaxSize, "a BAM carries 9 to 1785 bytes");
  const std::size_t packets = packet_count(data.size());
  std::vector<CanFrame> frames(packets + 1);
  CanFrame& cm = frames[0];
  cm.id = j1939_tp::can_id(kConnectionManagementPgn, source_address);
  const auto size = static_cast<std::uint32_t>(data.size());
  cm.data = {kBamControlByte, byte_of(size, 0), byte_of(size, 1), static_cast<std::uint8_t>(packets),
             kUnusedByte, byte_of(pgn, 0), byte_of(pgn, 1), byte_of(pgn, 2)};
  for (std::size_t k = 1; k <= packets; ++k) {
    CanFrame& dt = frames[k];
    dt.id = j1939_tp::can_id(kDataTransferPgn, source_address);
    dt.data.fill(kUnusedByte);
    dt.data[0] = static_cast<std::uint8_t>(k);
    const std::size_t first = (k - 1) * kBytesPerPacket;
    const std::size_t n = std::min(kBytesPerPacket, data.size() - first);
    std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(first), n, dt.data.begin() + 1);
  }
  return frames;
}

void BamReassembler::close(Session& s) {
  if (s.open) --open_;
  s.open = false;
}

void BamReassembler::expire(double t_s) {
  if (open_ == 0) return;
  for (Session& s : sessions_) {
    if (s.open && t_s - s.last_t_s > j1939_tp::kTimeoutS) {
      close(s);
      ++timeouts_;
    }
  }
}

BamReassembler::Result BamReassembler::accept(const CanFrame& frame, TransportMessage& out) {
  using namespace j1939_tp;
  if (!frame.extended) return Result::kNotTransport;
  const std::uint32_t pgn = pgn_of_can_id(frame.id);
  if (pgn != kConnectionManagementPgn && pgn != kDataTransferPgn) return Result::kNotTransport;
  expire(frame.t_s);
  Session& s = sessions_[frame.id & kSourceAddressMask];
  if (pgn == kConnectionManagementPgn) {
    if (frame.dlc < 8 || frame.data[0] != kBamControlByte) return Result::kConsumed;  // RTS/CTS or abort: not BAM
    const std::size_t size = frame.data[1] | std::size_t{frame.data[2]} << kByteBits;
    const std::size_t packets = frame.data[3];
    if (s.open) {
      close(s);
      ++aborted_;
    }
    // An announcement that contradicts itself opens nothing.
    if (size < kMinSize || size > kMaxSize || packets != packet_count(size)) return Result::kConsumed;
    s.open = true;
    ++open_;
    s.pgn = frame.data[5] | std::uint32_t{frame.data[6]} << kByteBits | std::uint32_t{frame.data[7]} << (2 * kByteBits);
    s.size = size;
    s.packets = packets;
    s.next_sequence = 1;
    s.last_t_s = frame.t_s;
    s.data.clear();
    s.data.reserve(size);
    return Result::kConsumed;
  }
  if (!s.open) {
    ++stray_packets_;
    return Result::kConsumed;
  }
  if (frame.dlc < 8 || frame.data[0] != s.next_sequence) {
    close(s);
    ++sequence_errors_;
    return Result::kConsumed;
  }
  const std::size_t n = std::min(kBytesPerPacket, s.size - s.data.size());
  s.data.insert(s.data.end(), frame.data.begin() + 1, frame.data.begin() + 1 + static_cast<std::ptrdiff_t>(n));
  s.last_t_s = frame.t_s;
  if (s.next_sequence++ < s.packets) return Result::kConsumed;
  close(s);
  ++completed_;
  out.t_s = frame.t_s;
  out.pgn = s.pgn;
  out.source_address = static_cast<std::uint8_t>(frame.id & kSourceAddressMask);
  out.data.swap(s.data);
  return Result::kComplete;
}

}  // namespace wb
