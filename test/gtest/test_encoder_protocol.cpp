// The firmware header on the host: quadrature table and frames byte-identical
// to the golden frames the Python decoder is tested against.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "encoder_protocol.h"

namespace
{

// Channel levels (A, B) of state s = (A << 1) | B.
void setLevels(wcenc::QuadratureDecoder& decoder, uint8_t state)
{
  decoder.update((state & 2u) != 0, (state & 1u) != 0);
}

const uint8_t kForward[4] = { 0, 2, 3, 1 };  // 00 -> 10 -> 11 -> 01

int positionInForwardCycle(uint8_t state)
{
  for (int i = 0; i < 4; ++i)
  {
    if (kForward[i] == state)
    {
      return i;
    }
  }
  return -1;
}

std::string hex(const uint8_t* data, size_t size)
{
  std::string out;
  char byte[3];
  for (size_t i = 0; i < size; ++i)
  {
    std::snprintf(byte, sizeof(byte), "%02x", data[i]);
    out += byte;
  }
  return out;
}

}  // namespace

TEST(QuadratureDecoder, EveryTransitionOfTheTable)
{
  for (uint8_t from = 0; from < 4; ++from)
  {
    for (uint8_t to = 0; to < 4; ++to)
    {
      wcenc::QuadratureDecoder decoder(from);
      setLevels(decoder, to);
      const int step = (positionInForwardCycle(to) - positionInForwardCycle(from) + 4) % 4;
      SCOPED_TRACE(testing::Message() << "from " << int(from) << " to " << int(to));
      EXPECT_EQ(decoder.state(), to);
      if (step == 0)
      {
        EXPECT_EQ(decoder.count(), 0);
        EXPECT_EQ(decoder.invalidTransitions(), 0u);
      }
      else if (step == 1)
      {
        EXPECT_EQ(decoder.count(), 1);
        EXPECT_EQ(decoder.invalidTransitions(), 0u);
      }
      else if (step == 3)
      {
        EXPECT_EQ(decoder.count(), -1);
        EXPECT_EQ(decoder.invalidTransitions(), 0u);
      }
      else
      {
        // Both channels changed: an edge was missed, the direction is unknown.
        EXPECT_EQ(decoder.count(), 0);
        EXPECT_EQ(decoder.invalidTransitions(), 1u);
      }
    }
  }
}

TEST(QuadratureDecoder, OneRevolutionOfAnH1Is128CountsEachWay)
{
  wcenc::QuadratureDecoder decoder(0);
  for (int edge = 1; edge <= 128; ++edge)  // 32 cycles x 4 edges
  {
    setLevels(decoder, kForward[edge % 4]);
  }
  EXPECT_EQ(decoder.count(), 128);
  for (int edge = 127; edge >= 0; --edge)
  {
    setLevels(decoder, kForward[edge % 4]);
  }
  EXPECT_EQ(decoder.count(), 0);
  EXPECT_EQ(decoder.invalidTransitions(), 0u);
}

TEST(EncoderFrames, Crc16IsCcittFalse)
{
  const uint8_t check[] = { '1', '2', '3', '4', '5', '6', '7', '8', '9' };
  EXPECT_EQ(wcenc::crc16CcittFalse(check, sizeof(check)), 0x29B1);
}

TEST(EncoderFrames, ByteIdenticalToTheGoldenFramesThePythonDecoderReads)
{
  std::ifstream golden(GOLDEN_FRAMES_PATH);
  ASSERT_TRUE(golden.good()) << GOLDEN_FRAMES_PATH;
  std::string line;
  int checked = 0;
  while (std::getline(golden, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    std::string kind, expected;
    fields >> kind;
    uint8_t frame[wcenc::kCountsFrameSize > wcenc::kBootFrameSize ? wcenc::kCountsFrameSize : wcenc::kBootFrameSize];
    size_t size = 0;
    if (kind == "counts")
    {
      unsigned long long sequence, time_us;
      long long left, right;
      fields >> sequence >> time_us >> left >> right >> expected;
      size = wcenc::encodeCountsFrame(frame, static_cast<uint32_t>(sequence), static_cast<uint32_t>(time_us),
                                      static_cast<int32_t>(left), static_cast<int32_t>(right));
      EXPECT_EQ(size, wcenc::kCountsFrameSize);
    }
    else
    {
      ASSERT_EQ(kind, "boot");
      unsigned counts_per_revolution, period_us;
      fields >> counts_per_revolution >> period_us >> expected;
      size = wcenc::encodeBootFrame(frame, static_cast<uint16_t>(counts_per_revolution), period_us);
      EXPECT_EQ(size, wcenc::kBootFrameSize);
    }
    EXPECT_EQ(hex(frame, size), expected) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 7);
}
