// Intel Galileo Gen 2 sketch: counts two US Digital H1 quadrature encoders
// (32 cycles/rev, decoded x4 = 128 counts/rev) and streams the absolute counts
// over the USB serial port every kPeriodUs. Frame format: encoder_protocol.h
// and the README. Build with the Arduino IDE's Intel i586 (Galileo) core.
#include "encoder_protocol.h"

namespace
{
// Channel pins. On the Galileo Gen 2 every digital pin but 7 and 8 can raise
// CHANGE interrupts; 2 and 3 are the fast (SoC-routed) ones, used for the left wheel.
const uint8_t kLeftA = 2;
const uint8_t kLeftB = 3;
const uint8_t kRightA = 4;
const uint8_t kRightB = 5;
const uint16_t kCountsPerRevolution = 128;
const uint32_t kPeriodUs = 10000;  // 100 frames/s
const long kBaud = 115200;         // USB CDC ignores it, a UART bridge does not

wcenc::QuadratureDecoder left_decoder;
wcenc::QuadratureDecoder right_decoder;
uint32_t sequence = 0;
uint32_t next_frame_us = 0;

void onLeftEdge()
{
  left_decoder.update(digitalRead(kLeftA), digitalRead(kLeftB));
}
void onRightEdge()
{
  right_decoder.update(digitalRead(kRightA), digitalRead(kRightB));
}
}  // namespace

void setup()
{
  pinMode(kLeftA, INPUT_PULLUP);
  pinMode(kLeftB, INPUT_PULLUP);
  pinMode(kRightA, INPUT_PULLUP);
  pinMode(kRightB, INPUT_PULLUP);
  left_decoder = wcenc::QuadratureDecoder((digitalRead(kLeftA) << 1) | digitalRead(kLeftB));
  right_decoder = wcenc::QuadratureDecoder((digitalRead(kRightA) << 1) | digitalRead(kRightB));
  attachInterrupt(kLeftA, onLeftEdge, CHANGE);
  attachInterrupt(kLeftB, onLeftEdge, CHANGE);
  attachInterrupt(kRightA, onRightEdge, CHANGE);
  attachInterrupt(kRightB, onRightEdge, CHANGE);
  Serial.begin(kBaud);
  uint8_t frame[wcenc::kBootFrameSize];
  Serial.write(frame, wcenc::encodeBootFrame(frame, kCountsPerRevolution, kPeriodUs));
  next_frame_us = micros() + kPeriodUs;
}

void loop()
{
  const uint32_t now_us = micros();
  if (static_cast<int32_t>(now_us - next_frame_us) < 0)
  {
    return;
  }
  next_frame_us += kPeriodUs;
  // The counts are 32-bit and the handlers may fire mid-read: copy both with
  // interrupts off so the frame holds one consistent instant.
  noInterrupts();
  const int32_t left = left_decoder.count();
  const int32_t right = right_decoder.count();
  interrupts();
  uint8_t frame[wcenc::kCountsFrameSize];
  Serial.write(frame, wcenc::encodeCountsFrame(frame, sequence++, now_us, left, right));
}
