// The encoder board's logic that does not touch hardware: x4 quadrature
// decoding and the frame encoder. Plain C++ (no Arduino headers, no heap) so
// the sketch and the host gtest compile the very same code. The frame layout is
// documented in src/wheelchair_localization/protocols/galileo.py and the README.
#ifndef WHEELCHAIR_LOCALIZATION_FIRMWARE_ENCODER_PROTOCOL_H
#define WHEELCHAIR_LOCALIZATION_FIRMWARE_ENCODER_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

namespace wcenc
{

// Channel state s = (A << 1) | B. Forward (A leads B) runs 00 -> 10 -> 11 -> 01 -> 00.
// kQuadratureStep[(previous << 2) | current] is the count change; both channels
// changing at once cannot be decoded (a missed edge) and is flagged invalid.
const int8_t kInvalidStep = 2;
// The table's rows and columns are the channel states: kept as a table.
// clang-format off
const int8_t kQuadratureStep[16] = {
  //        to: 00            01            10            11
  /* 00 */ 0,            -1,           +1,           kInvalidStep,
  /* 01 */ +1,           0,            kInvalidStep, -1,
  /* 10 */ -1,           kInvalidStep, 0,            +1,
  /* 11 */ kInvalidStep, +1,           -1,           0,
};
// clang-format on

class QuadratureDecoder
{
public:
  explicit QuadratureDecoder(uint8_t initial_state = 0) : state_(initial_state & 3u) {}

  // Call on every edge of A or B (or every poll) with the channel levels.
  void update(bool a, bool b)
  {
    const uint8_t current = static_cast<uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u));
    const int8_t step = kQuadratureStep[(state_ << 2) | current];
    if (step == kInvalidStep)
    {
      ++invalid_transitions_;
    }
    else
    {
      count_ += step;
    }
    state_ = current;
  }

  int32_t count() const { return count_; }
  uint32_t invalidTransitions() const { return invalid_transitions_; }
  uint8_t state() const { return state_; }

private:
  uint8_t state_;
  volatile int32_t count_ = 0;  // written by the interrupt handler
  uint32_t invalid_transitions_ = 0;
};

const uint8_t kSync0 = 0xAA;
const uint8_t kSync1 = 0x55;
const uint8_t kTypeCounts = 0x01;
const uint8_t kTypeBoot = 0x02;
const uint8_t kProtocolVersion = 1;
const size_t kCountsPayloadSize = 16;
const size_t kBootPayloadSize = 12;
const size_t kHeaderSize = 4;
const size_t kCrcSize = 2;
const size_t kCountsFrameSize = kHeaderSize + kCountsPayloadSize + kCrcSize;
const size_t kBootFrameSize = kHeaderSize + kBootPayloadSize + kCrcSize;

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial 0xFFFF, no reflection, no final XOR.
inline uint16_t crc16CcittFalse(const uint8_t* data, size_t size)
{
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < size; ++i)
  {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int bit = 0; bit < 8; ++bit)
    {
      crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

inline void putU16(uint8_t* out, uint16_t value)
{
  out[0] = static_cast<uint8_t>(value);
  out[1] = static_cast<uint8_t>(value >> 8);
}

inline void putU32(uint8_t* out, uint32_t value)
{
  for (int i = 0; i < 4; ++i)
  {
    out[i] = static_cast<uint8_t>(value >> (8 * i));
  }
}

// Writes sync, type, length and CRC around a payload already at out + kHeaderSize.
inline size_t finishFrame(uint8_t* out, uint8_t type, size_t payload_size)
{
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = type;
  out[3] = static_cast<uint8_t>(payload_size);
  putU16(out + kHeaderSize + payload_size, crc16CcittFalse(out + 2, 2 + payload_size));
  return kHeaderSize + payload_size + kCrcSize;
}

// `out` must hold kCountsFrameSize bytes. Returns the frame size.
inline size_t encodeCountsFrame(uint8_t* out, uint32_t sequence, uint32_t board_time_us, int32_t left_count,
                                int32_t right_count)
{
  uint8_t* payload = out + kHeaderSize;
  putU32(payload, sequence);
  putU32(payload + 4, board_time_us);
  putU32(payload + 8, static_cast<uint32_t>(left_count));
  putU32(payload + 12, static_cast<uint32_t>(right_count));
  return finishFrame(out, kTypeCounts, kCountsPayloadSize);
}

// `out` must hold kBootFrameSize bytes. Returns the frame size.
inline size_t encodeBootFrame(uint8_t* out, uint16_t counts_per_revolution, uint32_t period_us)
{
  uint8_t* payload = out + kHeaderSize;
  const char magic[5] = { 'W', 'C', 'E', 'N', 'C' };
  for (int i = 0; i < 5; ++i)
  {
    payload[i] = static_cast<uint8_t>(magic[i]);
  }
  payload[5] = kProtocolVersion;
  putU16(payload + 6, counts_per_revolution);
  putU32(payload + 8, period_us);
  return finishFrame(out, kTypeBoot, kBootPayloadSize);
}

}  // namespace wcenc

#endif  // WHEELCHAIR_LOCALIZATION_FIRMWARE_ENCODER_PROTOCOL_H
