#include "fw_standalone.h"

#include <avr/io.h>
#include <avr/pgmspace.h>
#include <util/delay.h>
#include <math.h>

#include "fw_config.h"
#include "fw_ekf.h"
#include "fw_link.h"
#include "fw_onboard.h"
#include "fw_output.h"
#include "fw_params.h"
#include "fw_standalone_wave.h"

static bool g_running = false;
static uint32_t g_startMs = 0;
static float g_wireR = 0.0f;  // tracked like RigProcessor::trackResistance (weight 0.2)

bool standaloneStrapped() {
    // Pin 7 is PD7 on the Uno: an input with its pull-up (the core's pinMode/digitalRead and their
    // pin tables are not linked, nor delay: with the rest of the core, 840 bytes of flash,
    // docs/decisions.md 66).
    DDRD &= (uint8_t)~_BV(DDD7);
    PORTD |= _BV(PORTD7);
    _delay_ms(3);  // the pull-up charges the pin; a jumper to GND holds it low
    return (PIND & _BV(PIND7)) == 0;
}

bool standaloneRunning() { return g_running; }

// The program's volts at t ms after the start: linear between the breakpoints, 0 after the last.
static float programVolts(uint32_t t_ms) {
    const uint32_t t10 = t_ms / 10;
    for (uint16_t i = 1; i < FW_SA_POINTS; ++i) {
        const uint16_t tb = pgm_read_word(&kFwSaWave[i][0]);
        if (t10 >= tb) continue;
        const uint16_t ta = pgm_read_word(&kFwSaWave[i - 1][0]);
        const float va = pgm_read_word(&kFwSaWave[i - 1][1]), vb = pgm_read_word(&kFwSaWave[i][1]);
        return 1e-3f * (va + (vb - va) * ((float)t_ms - 10.0f * ta) / (10.0f * (tb - ta)));
    }
    return 0.0f;
}

static uint32_t programEndMs() {
    const uint32_t end = 10UL * pgm_read_word(&kFwSaWave[FW_SA_POINTS - 1][0]);
    return end < SMA_STANDALONE_MAX_RUN_MS ? end : SMA_STANDALONE_MAX_RUN_MS;
}

void standaloneBegin() {
    outputZero();
    outputSetLimit(SMA_HARD_MAX_DUTY);
    samplerSetRate(SMA_ONBOARD_MAX_RATE_HZ);
    samplerSetAveraging(true);
    onboardBegin(FW_EKF_EXPLICIT);
    g_wireR = 0.0f;
    g_running = true;
    TxFrame('M').text("RUN").text(FW_SA_WAVE_NAME).hex(programEndMs()).send();
    samplerStart();
    g_startMs = samplerMillis();
}

void standaloneEnd(const char* reason) {
    if (!g_running) return;
    outputZero();  // output first, then the stream
    samplerStop();
    g_running = false;
    TxFrame('M').text("END").text(reason).hex(samplerMillis() - g_startMs).send();
}

void standaloneSample(const SampleSet& s) {
    if (!g_running) return;
    const uint32_t t = s.t_ms - g_startMs;
    if (onboardDiverged()) return standaloneEnd("EST");  // no temperature to watch: stop
    if (onboardTemperature() >= FW_SA_MAX_T_C) return standaloneEnd("TEMP");
    if (t >= programEndMs()) return standaloneEnd("TIME");
    const float R = onboardLastR();
    if (isfinite(R) && R > 0.0f) g_wireR = g_wireR > 0.0f ? g_wireR + 0.2f * (R - g_wireR) : R;
    float V = programVolts(t);
#if FW_SA_ACROSS_WIRE
    // Volts across the wire: the supply drives wire + R0 in series (4.2), as RigProcessor does.
    const float Rw = g_wireR > 0.0f ? g_wireR : FW_SA_MIN_WIRE_R;
    if (V > 0.0f) V *= (Rw + FW_R0) / Rw;
#endif
    if (V > FW_SA_MAX_V) V = FW_SA_MAX_V;
    bool clamped = false;
    outputSet((uint16_t)lroundf(V * FW_SA_DUTY_PER_V), &clamped);  // clamped to the hard maximum
}
