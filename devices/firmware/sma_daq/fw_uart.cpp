#include "fw_uart.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "fw_config.h"

namespace {
// Powers of two: the indices wrap by a mask. 128 as the Arduino build's SERIAL_TX_BUFFER_SIZE, so a
// 96-byte frame fits with the one before it partly sent.
const uint8_t kTxSize = 128, kRxSize = 64;
volatile uint8_t g_tx[kTxSize];
volatile uint8_t g_txHead = 0, g_txTail = 0;  // written at head by the loop, sent from tail by the ISR
volatile uint8_t g_rx[kRxSize];
volatile uint8_t g_rxHead = 0, g_rxTail = 0;
} // namespace

// One byte out per "data register empty"; off when the buffer is empty (uartWrite turns it on).
ISR(USART_UDRE_vect) {
    const uint8_t t = g_txTail;
    UDR0 = g_tx[t];
    const uint8_t n = (uint8_t)((t + 1) & (kTxSize - 1));
    g_txTail = n;
    if (n == g_txHead) UCSR0B &= (uint8_t)~_BV(UDRIE0);
}

// A byte in; a parity error or a full buffer drops it (HardwareSerial's rule).
ISR(USART_RX_vect) {
    const bool bad = UCSR0A & _BV(UPE0);
    const uint8_t c = UDR0;
    const uint8_t h = g_rxHead, n = (uint8_t)((h + 1) & (kRxSize - 1));
    if (bad || n == g_rxTail) return;
    g_rx[h] = c;
    g_rxHead = n;
}

void uartBegin() {
    // Double speed: UBRR = F_CPU / (8 baud) - 1, exact for 250 kbaud at 16 MHz (7), as HardwareSerial.
    // U2X before the divisor, as HardwareSerial::begin: simavr takes the byte time from both when
    // UBRR is written (the other order runs its UART at half the rate).
    const uint16_t ubrr = (uint16_t)(F_CPU / (8UL * SMA_BAUD) - 1);
    UCSR0A = _BV(U2X0);
    UBRR0H = (uint8_t)(ubrr >> 8);
    UBRR0L = (uint8_t)ubrr;
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
    UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

uint8_t uartAvailable() { return (uint8_t)((g_rxHead - g_rxTail) & (kRxSize - 1)); }

int16_t uartRead() {
    const uint8_t t = g_rxTail;
    if (t == g_rxHead) return -1;
    const uint8_t c = g_rx[t];
    g_rxTail = (uint8_t)((t + 1) & (kRxSize - 1));
    return c;
}

uint8_t uartAvailableForWrite() { return (uint8_t)((g_txTail - g_txHead - 1) & (kTxSize - 1)); }

void uartWrite(const uint8_t* data, uint8_t n) {
    for (uint8_t i = 0; i < n; ++i) {
        const uint8_t h = g_txHead, next = (uint8_t)((h + 1) & (kTxSize - 1));
        while (next == g_txTail) {
            // full: the ISR makes room (interrupts are on wherever the firmware sends)
        }
        g_tx[h] = data[i];
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
            g_txHead = next;
            UCSR0B |= _BV(UDRIE0);
        }
    }
}
