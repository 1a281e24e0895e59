#include "fw_output.h"

#include <Arduino.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "fw_config.h"

static uint16_t g_duty = 0;
static uint16_t g_limit = SMA_HARD_MAX_DUTY;

void outputBegin() {
    PORTB &= ~_BV(PORTB1); // pin 9 low before it becomes an output
    DDRB |= _BV(DDB1);
    // Mode 14 (fast PWM, TOP = ICR1), clk/1; OC1A left disconnected until duty > 0.
    TCCR1A = _BV(WGM11);
    TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS10);
    ICR1 = SMA_PWM_TOP;
    OCR1A = 0;
    g_duty = 0;
}

void outputZero() {
    TCCR1A &= ~(_BV(COM1A1) | _BV(COM1A0));
    PORTB &= ~_BV(PORTB1);
    OCR1A = 0;
    g_duty = 0;
}

uint16_t outputSet(uint16_t duty, bool* clamped) {
    *clamped = false;
    if (duty > g_limit) {
        duty = g_limit;
        *clamped = true;
    }
    if (duty == 0) {
        outputZero();
        return 0;
    }
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { OCR1A = duty; } // 16-bit register: write atomically
    TCCR1A |= _BV(COM1A1);                              // non-inverting PWM on OC1A
    g_duty = duty;
    return duty;
}

uint16_t outputDuty() { return g_duty; }

uint16_t outputSetLimit(uint16_t maxDuty) {
    g_limit = maxDuty > SMA_HARD_MAX_DUTY ? SMA_HARD_MAX_DUTY : maxDuty;
    if (g_duty > g_limit) {
        bool clamped;
        outputSet(g_limit, &clamped);
    }
    return g_limit;
}

uint16_t outputLimit() { return g_limit; }
