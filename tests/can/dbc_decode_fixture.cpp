// wb_dbc_decode_fixture DIR: for each message catalog writes DIR/<catalog>.dbc and
// DIR/<catalog>_decoded.csv, sample frames of every message and what CanDecoder makes of them:
// catalog,id_hex,extended,data_hex,signal,kind,value
// one row per signal per frame; kind is what the fixture put in the field (valid, not_available,
// error, reserved) and value the decoder's output in the DBC's unit (SI / to_si), "nan" when NaN.
// check_dbc_with_canmatrix.py decodes the same frames with canmatrix through the DBC.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "can/can_decoder.hpp"
#include "can/dbc_writer.hpp"
#include "can/j1939_codec.hpp"
#include "can/j1939_transport.hpp"
#include "can/message_catalog.hpp"

namespace {

constexpr int kRandomFrames = 20;  // per message, with random valid raw values
constexpr std::uint64_t kSeed = 0x5EED;

enum class Kind { kValid, kNotAvailable, kError, kReserved };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kValid: return "valid";
    case Kind::kNotAvailable: return "not_available";
    case Kind::kError: return "error";
    case Kind::kReserved: return "reserved";
  }
  return "?";
}

// A small deterministic generator (the fixture needs no statistics, only varied raw values).
struct Lcg {
  std::uint64_t state;
  std::uint64_t next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 11;
  }
};

std::uint64_t field_max(const wb::SignalSpec& s) {
  return s.coding == wb::SignalCoding::kJ1939 ? wb::raw_valid_max(s.bit_length) : (std::uint64_t{1} << s.bit_length) - 1;
}

// The raw value of `s` for a frame of the given pattern, and what it is.
struct Field {
  std::uint64_t raw;
  Kind kind;
};

Field field_for(const wb::SignalSpec& s, std::size_t index, int pattern, Lcg& random) {
  const bool j1939 = s.coding == wb::SignalCoding::kJ1939;
  switch (pattern) {
    case 0: return {0, Kind::kValid};
    case 1: return {field_max(s), Kind::kValid};
    case 2: if (j1939) return {wb::raw_not_available(s.bit_length), Kind::kNotAvailable}; break;
    case 3: if (j1939) return {wb::raw_error(s.bit_length), Kind::kError}; break;
    case 4:  // a reserved code (whole-byte fields have them: 0xFB, 0xFBxx) or, for states, not available
      if (j1939 && s.bit_length >= 8) return {wb::raw_valid_max(s.bit_length) + 1, Kind::kReserved};
      if (j1939) return {wb::raw_not_available(s.bit_length), Kind::kNotAvailable};
      break;
    case 5:  // signals alternate between not available and valid within one frame
      if (j1939 && index % 2 == 0) return {wb::raw_not_available(s.bit_length), Kind::kNotAvailable};
      break;
    default: break;
  }
  return {random.next() % (field_max(s) + 1), Kind::kValid};
}

void write_catalog(const std::string& dir, const wb::MessageCatalog& catalog) {
  std::ofstream dbc(dir + "/" + catalog.name() + ".dbc");
  wb::write_dbc(dbc, catalog);
  std::ofstream csv(dir + "/" + catalog.name() + "_decoded.csv");
  csv << "catalog,id_hex,extended,data_hex,signal,kind,value\n";
  wb::CanDecoder decoder(catalog);
  Lcg random{kSeed};
  constexpr int kPatterns = 6;
  for (const wb::MessageSpec& message : catalog.messages()) {
    for (int pattern = 0; pattern < kPatterns + kRandomFrames; ++pattern) {
      // The message's payload; a multi-packet one (EC1) reaches the decoder as its BAM frames.
      std::vector<std::uint8_t> payload(message.size_bytes, 0xFF);
      std::vector<Kind> kinds;
      for (std::size_t i = 0; i < message.signals.size(); ++i) {
        const wb::SignalSpec& s = message.signals[i];
        const Field f = field_for(s, i, pattern, random);
        wb::pack_bits(payload.data(), payload.size(), s.start_bit, s.bit_length, f.raw);
        kinds.push_back(f.kind);
      }
      std::vector<wb::CanFrame> frames;
      if (message.multi_packet()) {
        frames = wb::bam_frames(message.pgn, static_cast<std::uint8_t>(message.can_id & 0xFF), payload);
      } else {
        frames.emplace_back();
        frames.back().id = message.can_id;
        frames.back().extended = message.extended;
        std::copy(payload.begin(), payload.end(), frames.back().data.begin());
      }
      wb::SignalSnapshot snapshot(catalog.signals().size());
      for (const wb::CanFrame& frame : frames) decoder.decode(frame, snapshot);
      const std::uint32_t id = message.can_id;
      std::string data_hex;
      for (std::uint8_t byte : payload) {
        char two[3];
        std::snprintf(two, sizeof two, "%02X", byte);
        data_hex += two;
      }
      for (std::size_t i = 0; i < message.signals.size(); ++i) {
        const wb::SignalSpec& s = message.signals[i];
        if (s.index == wb::SignalSet::kAbsent) continue;  // a field no signal reads (VDS's bearing, pitch)
        const wb::SignalValue& v = snapshot.get(s.index);
        if (v.count != 1) throw std::runtime_error("decoder did not store " + s.name);
        char value[40];
        if (std::isnan(v.value)) {
          std::snprintf(value, sizeof value, "nan");
        } else {
          std::snprintf(value, sizeof value, "%.17g", v.value / s.to_si);
        }
        char row[160];
        std::snprintf(row, sizeof row, "%s,%X,%d,", catalog.name().c_str(), id, message.extended ? 1 : 0);
        csv << row << data_hex << "," << s.name << "," << kind_name(kinds[i]) << "," << value << "\n";
      }
    }
  }
  if (decoder.unknown_frames() != 0 || decoder.other_source_frames() != 0) throw std::runtime_error("frames ignored");
  if (!dbc || !csv) throw std::runtime_error("write failed in " + dir);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: wb_dbc_decode_fixture DIR\n";
    return 2;
  }
  try {
    for (const std::string& name : wb::catalog_names()) write_catalog(argv[1], wb::message_catalog(name));
    std::cout << "wrote the DBC and decoded samples of " << wb::catalog_names().size() << " catalogs to " << argv[1] << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "wb_dbc_decode_fixture: " << e.what() << "\n";
    return 3;
  }
}
