#include "fw_sampler.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "fw_config.h"
#include "fw_oversample.h"
#include "fw_output.h"

static volatile uint32_t g_ticks = 0;
static volatile uint16_t g_period = 1000 / SMA_DEFAULT_RATE_HZ;
static volatile uint16_t g_phase = 0;
static volatile bool g_streaming = false;
static volatile uint8_t g_channel = 0;  // channel being converted
static volatile uint8_t g_left = 0;     // rounds (A0, A1, A2) still to convert; 0: converter idle
static volatile uint8_t g_averages = 1; // conversions per channel for the next sample
static bool g_averaging = false;
static volatile bool g_ready = false;
static volatile uint16_t g_overruns = 0;
static uint16_t g_index = 0; // ISR only
static SampleSet g_busy;  // being converted (ISR only)
static SampleSet g_done;  // last complete sample
static uint16_t g_rate = SMA_DEFAULT_RATE_HZ;

static inline void startConversion(uint8_t ch) {
    ADMUX = _BV(REFS0) | ch; // AVcc reference, right adjusted
    ADCSRA |= _BV(ADSC) | _BV(ADIE);
}

void samplerBegin() {
    // Timer2 CTC, clk/64 = 250 kHz, 250 counts = 1 ms.
    TCCR2A = _BV(WGM21);
    TCCR2B = _BV(CS22);
    OCR2A = 249;
    TIMSK2 = _BV(OCIE2A);
    // ADC enabled, clk/128 = 125 kHz (each conversion ~104 us).
    ADCSRA = _BV(ADEN) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
}

bool samplerSetRate(uint16_t rateHz) {
    if (rateHz < SMA_MIN_RATE_HZ || rateHz > SMA_MAX_RATE_HZ || 1000 % rateHz != 0) return false;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        g_period = 1000 / rateHz;
        g_phase = 0;
    }
    g_rate = rateHz;
    samplerSetAveraging(g_averaging); // n follows the rate
    return true;
}

void samplerSetAveraging(bool on) {
    g_averaging = on;
    g_averages = on ? smaAdcAverages(g_rate) : 1; // one byte: atomic; a chain under way keeps its own count
}

uint16_t samplerRate() { return g_rate; }

void samplerStart() {
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        g_phase = 0;
        g_index = 0;
        g_ready = false;
        g_streaming = true;
    }
}

void samplerStop() { g_streaming = false; }

bool samplerTake(SampleSet* out) {
    bool got = false;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        if (g_ready) {
            *out = g_done;
            g_ready = false;
            got = true;
        }
    }
    return got;
}

uint16_t samplerOverruns() { return g_overruns; }

uint32_t samplerMillis() {
    uint32_t t;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { t = g_ticks; }
    return t;
}

uint32_t samplerMicros() {
    uint32_t t;
    uint8_t c;
    bool pending;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        t = g_ticks;
        c = TCNT2;
        pending = TIFR2 & _BV(OCF2A);
    }
    // A tick that has wrapped the count but whose interrupt has not run yet (a small count read).
    if (pending && c < 125) ++t;
    return t * 1000UL + (uint16_t)c * 4U;  // clk/64: 4 us a count
}

ISR(TIMER2_COMPA_vect) {
    ++g_ticks;
    if (!g_streaming) return;
    if (++g_phase < g_period) return;
    g_phase = 0;
    ++g_index;
    if (g_left != 0) { // previous chain still converting: smaAdcAverages() keeps it inside the period
        ++g_overruns;
        return;
    }
    g_busy.index = g_index;
    g_busy.t_ms = g_ticks;
    g_busy.duty = outputDuty();
    g_busy.n = g_averages;
    g_busy.adc[0] = g_busy.adc[1] = g_busy.adc[2] = 0;
    g_left = g_averages;
    g_channel = 0;
    startConversion(0);
}

ISR(ADC_vect) {
    g_busy.adc[g_channel] += ADC;
    if (++g_channel == 3) {
        g_channel = 0;
        if (--g_left == 0) { // chain complete
            ADCSRA &= ~_BV(ADIE);
            if (g_ready) ++g_overruns; // main loop did not collect the previous one
            g_done = g_busy;
            g_ready = true;
            return;
        }
    }
    startConversion(g_channel);
}
