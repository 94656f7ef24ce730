#pragma once
/// @file
/// The J1939 transport protocol's broadcast form (BAM, SAE J1939-21 §5.10): a message longer than
/// 8 bytes (EC1, 40 bytes, for instance) sent to the global address as one announcement and a
/// train of data packets, and its reassembly on the receiving side.
///
/// Frames (29-bit identifiers, priority 7, destination 0xFF global, the sender's SA):
/// - TP.CM_BAM, PGN 60416 (0xEC00): byte 1 control byte 32, bytes 2–3 the message size in bytes
///   (LSB first), byte 4 the number of packets ⌈size/7⌉, byte 5 0xFF, bytes 6–8 the PGN of the
///   packeted message (LSB first).
/// - TP.DT, PGN 60160 (0xEB00): byte 1 the sequence number 1..n, bytes 2–8 the next 7 bytes of the
///   message; bytes past its end are 0xFF.
/// A sender leaves 50 to 200 ms between packets (J1939-21); a receiver waits at most T1 = 750 ms
/// for the next packet.
///
/// Reassembly rules (BamReassembler), one session per source address:
/// - a TP.CM_BAM opens a session; one still open from the same SA is aborted (counted) and replaced;
/// - a TP.DT with the expected sequence number appends its bytes; the last one completes the
///   message, which is returned, stamped with that packet's time;
/// - a TP.DT out of sequence (a packet lost, repeated or reordered) drops the session (counted);
///   packets from an SA with no open session are counted as stray and ignored;
/// - a session whose next packet has not come 750 ms after the last drops (counted) — noticed at
///   the next frame from any SA (expire()), so the counts do not depend on when a caller looks;
/// - a TP.CM of another control byte (RTS/CTS, a connection abort) is not BAM and is ignored.

#include <array>
#include <cstdint>
#include <vector>

#include "can/can_frame.hpp"

namespace wb {

/// Constants of J1939-21's transport protocol.
namespace j1939_tp {
inline constexpr std::uint32_t kConnectionManagementPgn = 60416;  ///< TP.CM (0xEC00)
inline constexpr std::uint32_t kDataTransferPgn = 60160;          ///< TP.DT (0xEB00)
inline constexpr std::uint8_t kBamControlByte = 32;               ///< TP.CM_BAM
inline constexpr std::uint8_t kPriority = 7;                      ///< default priority of TP frames
inline constexpr std::uint8_t kGlobalAddress = 0xFF;              ///< destination of a broadcast
inline constexpr std::size_t kBytesPerPacket = 7;                 ///< message bytes per TP.DT
inline constexpr std::size_t kMinSize = 9;                        ///< shortest message sent by BAM [bytes]
inline constexpr std::size_t kMaxSize = 1785;                     ///< 255 packets × 7 bytes
inline constexpr double kMinPacketIntervalS = 0.050;  ///< shortest gap between BAM packets [s]
inline constexpr double kMaxPacketIntervalS = 0.200;  ///< longest gap between BAM packets [s]
inline constexpr double kTimeoutS = 0.750;            ///< T1: longest wait for the next packet [s]

/// Identifier of a TP.CM (`pgn` kConnectionManagementPgn) or TP.DT frame to the global address from `source_address`.
std::uint32_t can_id(std::uint32_t pgn, std::uint8_t source_address);
/// Number of TP.DT packets for a message of `size` bytes.
std::size_t packet_count(std::size_t size);
}  // namespace j1939_tp

/// A message reassembled from a BAM session.
struct TransportMessage {
  double t_s = 0.0;                 ///< time of its last packet [s]
  std::uint32_t pgn = 0;            ///< PGN of the packeted message
  std::uint8_t source_address = 0;  ///< its sender
  std::vector<std::uint8_t> data;   ///< its bytes, exactly the announced size
};

/// The frames that broadcast `data` (kMinSize..kMaxSize bytes) as PGN `pgn` from `source_address`:
/// the TP.CM_BAM, then the TP.DT packets in order. Their times are left at 0: the sender sets them.
std::vector<CanFrame> bam_frames(std::uint32_t pgn, std::uint8_t source_address, const std::vector<std::uint8_t>& data);

/// Reassembles BAM sessions, per source address, by the rules of the file comment.
class BamReassembler {
 public:
  /// What accept() made of a frame.
  enum class Result {
    kNotTransport,  ///< neither TP.CM nor TP.DT: the caller decodes it as a frame of its own
    kConsumed,      ///< a transport frame, no message completed
    kComplete,      ///< the last packet of a session: the message is in `out`
  };

  /// Takes one frame in time order (expiring sessions older than T1 first); fills `out` when a
  /// message completes.
  Result accept(const CanFrame& frame, TransportMessage& out);
  /// Drops the sessions whose last frame is more than T1 before t_s.
  void expire(double t_s);

  /// Messages reassembled.
  std::uint64_t completed() const { return completed_; }
  /// Sessions aborted by a new TP.CM_BAM from the same SA.
  std::uint64_t aborted() const { return aborted_; }
  /// Sessions dropped for a packet out of sequence (lost, repeated or reordered).
  std::uint64_t sequence_errors() const { return sequence_errors_; }
  /// Sessions dropped for a gap longer than T1.
  std::uint64_t timeouts() const { return timeouts_; }
  /// TP.DT packets from an SA with no open session.
  std::uint64_t stray_packets() const { return stray_packets_; }
  /// Sessions open now.
  std::size_t open_sessions() const { return open_; }

 private:
  struct Session {
    bool open = false;
    std::uint32_t pgn = 0;
    std::size_t size = 0;
    std::size_t packets = 0;
    std::size_t next_sequence = 1;
    double last_t_s = 0.0;
    std::vector<std::uint8_t> data;
  };

  void close(Session& s);

  std::array<Session, 256> sessions_{};
  std::size_t open_ = 0;
  std::uint64_t completed_ = 0, aborted_ = 0, sequence_errors_ = 0, timeouts_ = 0, stray_packets_ = 0;
};

}  // namespace wb
