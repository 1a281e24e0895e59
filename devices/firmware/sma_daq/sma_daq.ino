// SMA SelfSense DAQ firmware for an Arduino Uno (ATmega328P, 16 MHz).
//
// Samples A0 = V_T/2, A1 = V_SMA/2 (the ÷2 dividers of thesis 7.4 keep the 7 V
// drive inside the 0–5 V ADC) and A2 = laser V_out (4.1) at 10–500 Hz, drives
// the heating output on pin 9 (PWM → RC low-pass → inverting op-amp → supply
// analog input, net gain 4, thesis 7.2), and speaks the framed protocol of
// devices/protocol/PROTOCOL.md. Safety lives here too, because it must hold
// when the host has crashed: host silence for 300 ms → output 0 + F,WDT; a hard
// duty maximum; the AVR watchdog resets a hung loop with the output off.
#include <Arduino.h>
#include <avr/wdt.h>

#include "fw_config.h"
#include "fw_ekf.h"
#include "fw_link.h"
#include "fw_onboard.h"
#include "fw_output.h"
#include "fw_oversample.h"
#include "fw_sampler.h"
#include "fw_standalone.h"
#include "fw_uart.h"

// Saved reset cause; the watchdog is stopped before the C runtime initialises,
// otherwise a watchdog reset would keep resetting the board (datasheet 10.9.2).
uint8_t g_resetCause __attribute__((section(".noinit")));
void earlyWatchdogOff() __attribute__((naked, used, section(".init3")));
void earlyWatchdogOff() {
    g_resetCause = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

static bool g_handshaken = false;
static bool g_hostWatchArmed = false;
static uint32_t g_lastHostMs = 0;
static uint16_t g_wdtTrips = 0;
static uint16_t g_lastSampleIndex = 0;
static bool g_averaged = false; // the host asked for P frames in its handshake

static void ack(const HostFrame& f, uint32_t value, bool clamped = false) {
    TxFrame a('A');
    a.hex(f.seq);
    char c[2] = {f.type, 0};
    a.text(c).hex(value);
    if (clamped) a.text("C");
    a.send();
}

static void nak(const HostFrame& f, uint8_t code) {
    char c[2] = {f.type, 0};
    TxFrame('N').hex(f.seq).text(c).hex(code).send();
}

// granted: the features of an H,<features> handshake, sent as a 9th field; a bare H
// (granted < 0) gets the 8 fields protocol 1.0 had, so an old host parses it as before.
static void sendIdentity(uint16_t hostSeq, int16_t granted) {
    TxFrame i('I');
    i.hex(hostSeq)
        .text(SMA_FW_NAME)
        .hex(SMA_PROTO_VERSION)
        .text(SMA_FW_VERSION)
        .hex(10)
        .hex(SMA_PWM_TOP)
        .hex(SMA_HARD_MAX_DUTY)
        .hex(samplerRate());
    if (granted >= 0) i.hex((uint16_t)granted);
    i.send();
}

static void sendStatus() {
    const LinkCounters& c = linkCounters();
    TxFrame('T')
        .hex(c.crcErrors)
        .hex(c.malformed)
        .hex(c.overflows)
        .hex(g_wdtTrips)
        .hex(c.txDrops + samplerOverruns())
        .hex(c.rxFrames)
        .send();
}

// The on-board EKF the handshake granted (or none); it restarts at the rest state.
static void startEstimator(uint16_t granted) {
    if (granted & (SMA_FEATURE_EKF_EXPLICIT | SMA_FEATURE_EKF_AUG)) {
        if (samplerRate() > SMA_ONBOARD_MAX_RATE_HZ) samplerSetRate(SMA_ONBOARD_MAX_RATE_HZ);
        onboardBegin((granted & SMA_FEATURE_EKF_AUG) ? FW_EKF_AUG : FW_EKF_EXPLICIT);
    } else {
        onboardEnd();
    }
}

static void handle(const HostFrame& f) {
    // A host took over: the standalone program stops (0 V) before the frame is served.
    if (standaloneRunning()) standaloneEnd("HOST");
    // Any valid frame proves the host is alive (malformed ones never get here).
    g_lastHostMs = samplerMillis();
    g_hostWatchArmed = true;
    const bool needsArg = f.type == 'R' || f.type == 'O' || f.type == 'L';
    switch (f.type) {
    case 'H': {
        samplerStop();
        outputZero();
        outputSetLimit(SMA_HARD_MAX_DUTY);
        g_handshaken = true;
        uint16_t granted = f.hasArg ? (uint16_t)(f.arg & SMA_FEATURES_SUPPORTED) : 0;
        if (granted & SMA_FEATURE_EKF_AUG) granted &= ~SMA_FEATURE_EKF_EXPLICIT; // one estimator at a time
        g_averaged = (granted & SMA_FEATURE_AVERAGED) != 0;
        samplerSetAveraging(g_averaged);
        startEstimator(granted);
        sendIdentity(f.seq, f.hasArg ? (int16_t)granted : -1);
        return;
    }
    case 'K':
        return;
    case 'Q':
        sendStatus();
        return;
    case 'R': case 'G': case 'X': case 'O': case 'L':
        break;
    default:
        nak(f, 1);
        return;
    }
    if (needsArg != f.hasArg) {
        nak(f, 2);
        return;
    }
    if (!g_handshaken) {
        nak(f, 4);
        return;
    }
    switch (f.type) {
    case 'R':
        if (f.arg > 0xFFFF || (onboardActive() && f.arg > SMA_ONBOARD_MAX_RATE_HZ) ||
            !samplerSetRate((uint16_t)f.arg))
            nak(f, 3);
        else ack(f, samplerRate());
        return;
    case 'G':
        g_lastSampleIndex = 0;
        onboardRestart();
        samplerStart();
        ack(f, samplerRate());
        return;
    case 'X':
        outputZero(); // output first, then the stream
        samplerStop();
        ack(f, 0);
        return;
    case 'O': {
        bool clamped = false;
        uint16_t applied = outputSet(f.arg > SMA_PWM_TOP ? SMA_PWM_TOP + 1 : (uint16_t)f.arg, &clamped);
        ack(f, applied, clamped || f.arg > SMA_PWM_TOP);
        return;
    }
    case 'L':
        if (f.arg > SMA_HARD_MAX_DUTY) nak(f, 3);
        else ack(f, outputSetLimit((uint16_t)f.arg));
        return;
    }
}

// Averaged (the host asked): P, the means in tenths of a count and n; else S as in 1.0. Its own
// frame, so the 97-byte TxFrame is off the stack while the on-board EKF steps (the stack's peak).
static __attribute__((noinline)) void sendSample(const SampleSet& s, uint16_t reading[3]) {
    for (uint8_t c = 0; c < 3; ++c) reading[c] = g_averaged ? smaAdcTenths(s.adc[c], s.n) : s.adc[c];
    TxFrame t(g_averaged ? 'P' : 'S');
    t.hex(s.t_ms, 8);
    for (uint8_t c = 0; c < 3; ++c) t.hex(reading[c], g_averaged ? 4 : 3);
    t.hex(s.duty, 3);
    if (g_averaged) t.hex(s.n);
    t.send(true);
}

void setup() {
    outputBegin(); // output low before anything else
    uartBegin();
    samplerBegin();
    wdt_enable(WDTO_250MS);
    TxFrame('B').text(SMA_FW_NAME).hex(SMA_PROTO_VERSION).text(SMA_FW_VERSION).send();
    if (g_resetCause & (_BV(WDRF) | _BV(BORF))) TxFrame('F').text("RST").hex(g_resetCause).send();
    if (standaloneStrapped()) {  // pin 7 to GND: no host, play the stored program (fw_standalone.h)
        g_averaged = true;
        standaloneBegin();
    }
}

// The sketch's own main in place of the Arduino core's: the core's init() starts Timer0 (millis,
// micros: an interrupt every 1.024 ms, also during each on-board EKF step) and sets up Timer1,
// Timer2 and the ADC, which outputBegin and samplerBegin set again anyway; the firmware's clock is
// the sampler's 1 kHz tick (samplerMillis). Without init, millis/micros/delay, pinMode/digitalRead
// and main's serialEventRun ~0.8 KB of flash is free for the on-board EKF (docs/decisions.md 66).
// The Arduino IDE links the sketch's main before the core's.
int main() {
    sei();  // as the core's init(): the UART driver sends from its interrupt
    setup();
    for (;;) loop();
}

void loop() {
    wdt_reset();
    HostFrame f;
    // Bounded per pass, so a flood of input cannot starve sampling or the watchdog.
    for (uint8_t i = 0; i < 64 && uartAvailable() > 0; ++i)
        if (linkPush((char)uartRead(), &f)) handle(f);

    SampleSet s;
    if (samplerTake(&s)) {
        // Samples the main loop missed still take their numbers: the host sees the gap.
        const uint16_t lost = (uint16_t)(s.index - g_lastSampleIndex - 1);
        if (lost != 0) linkSkip(lost);
        g_lastSampleIndex = s.index;
        uint16_t reading[3];
        sendSample(s, reading);
        // The on-board estimate of this sample follows it (E frame), from the same readings.
        onboardSample(s.t_ms, reading, g_averaged);
        standaloneSample(s);
    }

    if (g_hostWatchArmed && (uint32_t)(samplerMillis() - g_lastHostMs) >= SMA_HOST_TIMEOUT_MS) {
        outputZero();
        g_hostWatchArmed = false; // re-armed by the next valid frame; output stays 0 until the next O
        ++g_wdtTrips;
        TxFrame('F').text("WDT").hex(samplerMillis() - g_lastHostMs).send();
    }
}
