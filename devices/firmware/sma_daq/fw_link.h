#pragma once
// Framing on the device side of devices/protocol/PROTOCOL.md: assembles host
// frames from the UART byte by byte (CRC-checked, bounded, resynchronising on
// '$') and writes device frames with their sequence number and CRC.
#include <stdint.h>

struct HostFrame {
    char type;
    uint16_t seq;
    bool hasArg;
    uint32_t arg;
};

struct LinkCounters {
    uint16_t crcErrors;
    uint16_t malformed;
    uint16_t overflows; // frames longer than the receive buffer
    uint16_t rxFrames;  // valid frames
    uint16_t txDrops;   // frames numbered but not sent (TX buffer full)
};

// Feeds one received byte; true when it completed a valid frame (CRC and syntax).
bool linkPush(char c, HostFrame* out);
const LinkCounters& linkCounters();

// Device frames. Each takes the next sequence number.
class TxFrame {
public:
    explicit TxFrame(char type);
    TxFrame& hex(uint32_t v, uint8_t minDigits = 1);
    TxFrame& text(const char* s);
    // Sends the frame; when mayDrop and the TX buffer lacks room, drops it instead
    // of blocking (its number is used anyway, so the host sees the gap).
    void send(bool mayDrop = false);

private:
    void put(char c);
    void digits(uint32_t v, uint8_t minDigits);
    char buf_[96];
    uint8_t len_;
};

// Skips n sequence numbers (samples that were never taken), counting them as drops.
void linkSkip(uint16_t n);
void linkResetSequence();
