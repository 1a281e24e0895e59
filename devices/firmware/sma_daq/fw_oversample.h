#pragma once
// How the DAQ averages its ADC conversions (PROTOCOL.md, "Averaged samples"). The single place
// the rule is defined: the firmware (fw_sampler.cpp, sma_daq.ino) and the simulated rig
// (devices/simulated/simulated_daq.cpp) both include this header, so the simulation averages
// exactly as many conversions, and rounds exactly as, the board does. Plain C++11 for avr-gcc 5.4.
#include <stdint.h>

// One conversion is 13 ADC clocks at 16 MHz / 128 = 125 kHz: 104 us (ATmega328P datasheet,
// "Prescaling and Conversion Timing"; simavr times it the same). 128 us leaves room for the ADC
// interrupt that starts the next one and for the UART and tick interrupts that may delay it.
#define SMA_ADC_CONVERSION_BUDGET_US 128UL
// 64 x 1023 = 65472: one channel's sum still fits 16 bits.
#define SMA_ADC_MAX_AVERAGES 64
// The averaged reading is reported in tenths of a count (one decimal more than the ADC).
#define SMA_ADC_TENTHS 10

// Conversions per channel and sample at rateHz: the largest power of two <= 64 whose
// 3 channels x N x 128 us fit the sample period 1/rateHz, so the chain always ends before the
// next tick starts one: 10-40 Hz: 64, 50 Hz: 32, 100-125 Hz: 16, 200-250 Hz: 8, 500 Hz: 4.
static inline uint8_t smaAdcAverages(uint16_t rateHz) {
    uint8_t n = SMA_ADC_MAX_AVERAGES;
    while (n > 1 && (uint32_t)rateHz * n * (3 * SMA_ADC_CONVERSION_BUDGET_US) > 1000000UL) n >>= 1;
    return n;
}

// The mean of n conversions whose sum is `sum`, in tenths of a count, rounded half up:
// (10 sum + n/2) / n in integers, so host and firmware get the same digit.
static inline uint16_t smaAdcTenths(uint16_t sum, uint8_t n) {
    return (uint16_t)(((uint32_t)sum * SMA_ADC_TENTHS + n / 2) / n);
}
