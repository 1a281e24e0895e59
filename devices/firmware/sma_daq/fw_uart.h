#pragma once
// UART0 at SMA_BAUD, 8N1, with interrupt-driven ring buffers: the firmware's own in place of the
// Arduino core's HardwareSerial (`Serial`), whose transmit interrupt took ~120 cycles a byte (it
// calls a member function, so it saves every call-clobbered register): ~30 bytes go out during each
// on-board EKF step, ~3.5 k cycles of it (docs/decisions.md 55). The same behaviour the link needs:
// a frame waits for room unless the caller checks the room first (fw_link.cpp), received bytes wait
// in a 64-byte buffer and are dropped when it is full.
#include <stdint.h>

void uartBegin();
uint8_t uartAvailable();          // received bytes waiting
int16_t uartRead();               // the next received byte, -1: none
uint8_t uartAvailableForWrite();  // room in the transmit buffer
void uartWrite(const uint8_t* data, uint8_t n);
