#pragma once
/// @file
/// Decodes frames into a SignalSnapshot, in SI (J1939 percentages become fractions, rpm rad/s, km/h
/// m/s), by the vehicle's catalog. Error and not-available codes become NaN. Frames the catalog does
/// not know are counted and ignored.
///
/// J1939 catalogs: a message is found by its PGN whatever the source address (SA, the identifier's
/// low byte), and each signal takes its values from the SA its DecoderOptions entry names. Real
/// trucks send the same PGN from several SAs, and some senders fill with "not available" the very
/// fields another sender fills with values (J1939-71 §5.1.4: such a code is "no data", not a value).
/// The rule, per signal:
/// - a fixed SA (the default, kCatalogSender: the SA of the catalog message's can_id, e.g. 0x00 the
///   engine for EEC1/EEC2/CCVS1, 0x03 the transmission for ETC2; or any 0..253): only frames from
///   that SA feed the signal. Its value, valid or not, is stored; a not-available or error value
///   from that SA is stored as NaN (the chosen sender says it does not know). Frames from other
///   SAs are ignored for the signal.
/// - kAnySender: a valid value from any SA is stored and that SA becomes the signal's current
///   source. A not-available or error value is stored (as NaN) only when it comes from the current
///   source, or when no valid value has been received yet; from any other SA it is ignored, so a
///   second sender's "not available" never overwrites a valid value. Use it when exactly one node
///   fills the field and others may send not-available; two nodes that both send valid values would
///   alternate, so name one of them instead.
/// A signal that is not stored keeps its value, time and count: an estimator sees a held value by
/// its t_s and count not advancing, as for a dropped frame.
///
/// Counters: unknown_frames() are identifiers the catalog does not have; other_source_frames() are
/// frames of a catalog message that fed none of its signals because of their SA (by either rule);
/// ignored_values(i) counts, per signal, the values not stored for that reason. Catalogs that are
/// not J1939 (the shuttle's 11-bit ids) match the identifier exactly and have no SA.
///
/// Multi-packet messages (J1939 only): TP.CM_BAM and TP.DT frames go to a BamReassembler
/// (can/j1939_transport.hpp: one session per SA, a new announcement aborts the old session, a
/// packet out of sequence or a gap over 750 ms drops it). A reassembled message is decoded like a
/// frame of the catalog message with its PGN, from the SA that sent it and stamped with its last
/// packet's time; one whose PGN the catalog lacks counts once in unknown_frames(). Transport
/// frames themselves are never unknown frames.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "can/can_frame.hpp"
#include "can/j1939_transport.hpp"
#include "can/message_catalog.hpp"
#include "core/signal_snapshot.hpp"

namespace wb {

/// Which J1939 source address feeds each decoded signal. A replay map file or a scenario can fill it;
/// the default (every signal from its catalog message's own sender) suits the closed-loop bus.
struct DecoderOptions {
  /// The SA in the catalog message's can_id (the default).
  static constexpr int kCatalogSender = -1;
  /// Any SA; not-available or error never overwrites a valid value from another SA.
  static constexpr int kAnySender = -2;
  /// Largest SA a node may send from (254 is the null address, 255 global).
  static constexpr int kMaxSourceAddress = 253;

  /// The preference of every signal not in by_signal: kCatalogSender, kAnySender or an SA 0..253.
  int default_preference = kCatalogSender;
  /// Per signal name, its own preference.
  std::map<std::string, int> by_signal;

  /// Sets the source address preference of `signal`; returns *this for chaining.
  DecoderOptions& set(SignalName signal, int preference) {
    by_signal[std::string(signal.name)] = preference;
    return *this;
  }
  /// The preference of the signal called `name`.
  int preference(const std::string& name) const {
    const auto it = by_signal.find(name);
    return it == by_signal.end() ? default_preference : it->second;
  }
  /// Every signal with the same preference.
  static DecoderOptions every_signal(int preference) {
    DecoderOptions options;
    options.default_preference = preference;
    return options;
  }
  /// Throws InputError naming the signal and value when an entry is none of the three kinds.
  void validate() const;
};

/// The estimators' side of the bus: frames in, latest signal values out.
class CanDecoder {
 public:
  /// Decodes by `catalog`, which must outlive the decoder, with each signal's source address taken
  /// from `options`. Throws InputError for invalid options, or for options other than
  /// kCatalogSender on a catalog that is not J1939.
  explicit CanDecoder(const MessageCatalog& catalog, const DecoderOptions& options = {});
  /// Sets every catalog signal the frame carries in out, stamped with frame.t_s, by the source
  /// address rule above. A signal whose field lies past the frame's dlc, or a multiplexed one its
  /// multiplexor does not select, is left as it was.
  void decode(const CanFrame& frame, SignalSnapshot& out);

  /// The transport protocol's reassembly, with its counters (J1939 catalogs).
  const BamReassembler& transport() const { return transport_; }
  /// Frames ignored so far: identifiers the catalog does not have (and reassembled messages of
  /// PGNs it does not have).
  std::uint64_t unknown_frames() const { return unknown_frames_; }
  /// Frames of a catalog message ignored so far because of their source address: none of the
  /// message's signals took a value from them.
  std::uint64_t other_source_frames() const { return other_source_frames_; }
  /// Values of signal i (of the catalog's SignalSet) not stored so far because of their source address.
  std::uint64_t ignored_values(std::size_t i) const { return ignored_values_[i]; }
  /// The SA that delivered the last valid value of signal i, or −1 if none has (or the catalog has no SAs).
  int current_source(std::size_t i) const { return last_valid_sa_[i]; }

 private:
  /// Whether a value of `signal` (NaN when not valid) from `sa`, in a frame of `message`, is stored.
  bool accepts(const MessageSpec& message, const SignalSpec& signal, int sa, bool valid) const;
  /// Stores the fields `read` gives (read(signal, raw) is false for a field the payload does not
  /// carry) of a message from `sa`, by the source-address rule.
  template <class Read>
  void decode_fields(const MessageSpec& message, int sa, double t_s, SignalSnapshot& out, const Read& read);

  const MessageCatalog& catalog_;
  DecoderOptions options_;
  std::uint64_t unknown_frames_ = 0;
  std::uint64_t other_source_frames_ = 0;
  std::vector<int> preference_;  // per signal of the catalog's set
  std::vector<std::uint64_t> ignored_values_;
  std::vector<int> last_valid_sa_;
  BamReassembler transport_;
  TransportMessage reassembled_;
};

}  // namespace wb
