#pragma once
// The heating drive: Timer1 fast PWM on pin 9 (OC1A), clamped to the hard and
// soft duty limits. Zero means the pin is disconnected from the timer and held
// low, since fast PWM still emits a one-clock pulse per period at OCR1A = 0.
#include <stdint.h>

void outputBegin();
// Sets the duty (0..SMA_PWM_TOP) clamped to the limits; returns the applied value
// and sets *clamped when it had to be reduced.
uint16_t outputSet(uint16_t duty, bool* clamped);
void outputZero();
uint16_t outputDuty();
// Soft limit <= SMA_HARD_MAX_DUTY; lowers the present output if needed. Returns the limit in force.
uint16_t outputSetLimit(uint16_t maxDuty);
uint16_t outputLimit();
