#include "fw_onboard.h"

#include <avr/io.h>
#include <math.h>
#include <string.h>

#include "fw_ekf.h"
#include "fw_link.h"
#include "fw_params.h"

static FwEkf g_ekf;
static bool g_active = false;
static float g_lastR = NAN;

float onboardTemperature() { return g_ekf.x[0]; }
bool onboardDiverged() { return g_ekf.diverged; }
float onboardLastR() { return g_lastR; }

void onboardBegin(uint8_t form) {
    fwEkfReset(&g_ekf, form);
    g_active = true;
    DDRB |= _BV(DDB5);
    PORTB &= ~_BV(PORTB5);
}

void onboardRestart() {
    if (g_active) fwEkfReset(&g_ekf, g_ekf.form);
}

void onboardEnd() { g_active = false; }

bool onboardActive() { return g_active; }

static uint32_t bits(float v) {
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

// SignalConditioner::condition (devices/rig/signal_conditioner.cpp) in single precision.
static float resistance(float V_T, float V_sma, float countsSma) {
    if (!((V_T - V_sma) / FW_R0 >= FW_MIN_CURRENT)) return NAN;
    if (!(countsSma >= FW_MIN_READING_COUNTS - 1e-6f)) return NAN;
    return V_sma / (V_T - V_sma) * FW_R0;
}

// Its own frame, not onboardSample's: the 97-byte TxFrame is then off the stack while a step runs
// (the stack's peak).
static __attribute__((noinline)) void sendEstimate(uint32_t t_ms, uint32_t us, bool measured) {
    const uint8_t flags = (uint8_t)(g_ekf.lastZone | (g_ekf.diverged ? 0x10 : 0) | (measured ? 0 : 0x20));
    TxFrame f('E');
    f.hex(t_ms, 8)
        .hex(bits(g_ekf.x[0]), 8)
        .hex(bits(g_ekf.x[1]), 8)
        .hex(bits(fwEkfDisplacement(&g_ekf)), 8)
        .hex(bits(g_ekf.P[0][0]), 8)
        .hex(bits(g_ekf.P[1][1]), 8)
        .hex(flags, 2)
        .hex(us > 0xFFFF ? 0xFFFF : us);
    if (g_ekf.form == FW_EKF_AUG) f.hex(bits(g_ekf.x[2]), 8).hex(bits(g_ekf.x[3]), 8);
    f.send(true);
}

void onboardSample(uint32_t t_ms, const uint16_t counts[3], bool tenths) {
    if (!g_active) return;
    const float scale = tenths ? 0.1f : 1.0f;
    const float cT = counts[0] * scale, cS = counts[1] * scale;
    const float V_T = cT * FW_VOLTS_PER_COUNT_VT, V_sma = cS * FW_VOLTS_PER_COUNT_VSMA;
    const float z = resistance(V_T, V_sma, cS);
    g_lastR = z;
    const uint32_t t0 = samplerMicros();
    PORTB |= _BV(PORTB5);
    fwEkfStep(&g_ekf, t_ms, V_sma, z);
    PORTB &= ~_BV(PORTB5);
    const uint32_t us = samplerMicros() - t0;
    sendEstimate(t_ms, us, isfinite(z));
}
