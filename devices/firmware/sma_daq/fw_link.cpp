#include "fw_link.h"

#include <Arduino.h>
#include <util/crc16.h>

#include "fw_uart.h"

static char g_rx[40];
static uint8_t g_rxLen = 0;
static uint8_t g_rxState = 0; // 0 idle, 1 in frame, 2 skipping to the end of a bad frame
static LinkCounters g_counters = {0, 0, 0, 0, 0};
static uint16_t g_txSeq = 0;

const LinkCounters& linkCounters() { return g_counters; }

static int8_t hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

// Parses 1..maxDigits hex digits in [p, end); false on anything else.
static bool parseHex(const char* p, const char* end, uint8_t maxDigits, uint32_t* out) {
    if (p >= end || end - p > maxDigits) return false;
    uint32_t v = 0;
    for (; p < end; ++p) {
        int8_t d = hexDigit(*p);
        if (d < 0) return false;
        v = (v << 4) | (uint8_t)d;
    }
    *out = v;
    return true;
}

// body = "T,SEQ[,ARG]" ; host commands carry at most one argument.
static bool parseBody(const char* body, uint8_t n, HostFrame* out) {
    if (n < 3 || body[0] < 'A' || body[0] > 'Z' || body[1] != ',') return false;
    const char* end = body + n;
    const char* seqStart = body + 2;
    const char* comma = seqStart;
    while (comma < end && *comma != ',') ++comma;
    uint32_t seq;
    if (!parseHex(seqStart, comma, 4, &seq)) return false;
    out->type = body[0];
    out->seq = (uint16_t)seq;
    out->hasArg = false;
    out->arg = 0;
    if (comma == end) return true;
    if (!parseHex(comma + 1, end, 8, &out->arg)) return false;
    out->hasArg = true;
    return true;
}

static bool finishFrame(HostFrame* out) {
    uint8_t n = g_rxLen;
    if (n > 0 && g_rx[n - 1] == '\r') --n;
    if (n < 4 || g_rx[n - 3] != '*') {
        ++g_counters.malformed;
        return false;
    }
    uint32_t cc;
    if (!parseHex(g_rx + n - 2, g_rx + n, 2, &cc)) {
        ++g_counters.malformed;
        return false;
    }
    uint8_t crc = 0;
    for (uint8_t i = 0; i < n - 3; ++i) crc = _crc8_ccitt_update(crc, (uint8_t)g_rx[i]);
    if (crc != (uint8_t)cc) {
        ++g_counters.crcErrors;
        return false;
    }
    if (!parseBody(g_rx, n - 3, out)) {
        ++g_counters.malformed;
        return false;
    }
    ++g_counters.rxFrames;
    return true;
}

bool linkPush(char c, HostFrame* out) {
    if (c == '$') { // always (re)starts a frame, abandoning a partial one
        g_rxState = 1;
        g_rxLen = 0;
        return false;
    }
    if (g_rxState == 0) return false;
    if (c == '\n') {
        bool inFrame = g_rxState == 1;
        g_rxState = 0;
        return inFrame && finishFrame(out);
    }
    if (g_rxState == 2) return false;
    if ((uint8_t)c < 0x20 && c != '\r') {
        ++g_counters.malformed;
        g_rxState = 2;
        return false;
    }
    if (g_rxLen >= sizeof(g_rx)) {
        ++g_counters.overflows;
        g_rxState = 2;
        return false;
    }
    g_rx[g_rxLen++] = c;
    return false;
}

void linkSkip(uint16_t n) {
    g_txSeq += n;
    g_counters.txDrops += n;
}

void linkResetSequence() { g_txSeq = 0; }

TxFrame::TxFrame(char type) : len_(0) {
    put('$');
    put(type);
    put(',');
    digits(g_txSeq++, 4);
}

void TxFrame::put(char c) {
    if (len_ < sizeof(buf_) - 4) buf_[len_++] = c; // room kept for "*CC\n"
}

// An upper-case hex digit computed, not looked up: a table would take 17 bytes of RAM (.data), which
// the on-board EKF's carried Jacobian needs (docs/decisions.md 71).
static char hexChar(uint8_t d) { return (char)(d < 10 ? '0' + d : 'A' - 10 + d); }

void TxFrame::digits(uint32_t v, uint8_t minDigits) {
    char tmp[8];
    uint8_t n = 0;
    do {
        tmp[n++] = hexChar((uint8_t)(v & 0xF));
        v >>= 4;
    } while (v != 0 && n < 8);
    while (n < minDigits && n < 8) tmp[n++] = '0';
    while (n > 0) put(tmp[--n]);
}

TxFrame& TxFrame::hex(uint32_t v, uint8_t minDigits) {
    put(',');
    digits(v, minDigits);
    return *this;
}

TxFrame& TxFrame::text(const char* s) {
    put(',');
    while (*s) put(*s++);
    return *this;
}

void TxFrame::send(bool mayDrop) {
    uint8_t crc = 0;
    for (uint8_t i = 1; i < len_; ++i) crc = _crc8_ccitt_update(crc, (uint8_t)buf_[i]);
    buf_[len_++] = '*';
    buf_[len_++] = hexChar((uint8_t)(crc >> 4));
    buf_[len_++] = hexChar((uint8_t)(crc & 0xF));
    buf_[len_++] = '\n';
    if (mayDrop && uartAvailableForWrite() < len_) {
        ++g_counters.txDrops;
        return;
    }
    uartWrite((const uint8_t*)buf_, len_);
}
