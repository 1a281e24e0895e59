#pragma once
// Build-time constants of the SMA DAQ firmware (see devices/protocol/PROTOCOL.md).

#define SMA_FW_NAME "SMADAQ"
#define SMA_FW_VERSION "1.2.0"
#define SMA_PROTO_VERSION 1

// Handshake feature bits (H,<features> -> I,...,<granted>; PROTOCOL.md). A host that sends a
// bare H gets the protocol-1.0 stream; one that asks gets what this firmware has.
#define SMA_FEATURE_AVERAGED 0x1 // P frames: per-channel means of n conversions, in tenths of a count
#define SMA_FEATURE_EKF_EXPLICIT 0x2 // E frames: the on-board 2-state explicit EKF (3.6.1.2)
#define SMA_FEATURE_EKF_AUG 0x4      // E frames: the on-board 4-state augmented EKF (6.5); wins over 0x2
#define SMA_FEATURES_SUPPORTED (SMA_FEATURE_AVERAGED | SMA_FEATURE_EKF_EXPLICIT | SMA_FEATURE_EKF_AUG)
// The on-board EKF steps once per sample and needs up to ~4.7 ms (2-state) or ~5.9 ms (4-state;
// docs/devices.md): rates above this are refused
// (NAK 3) while it runs, and a handshake that starts it brings a faster rate down to this.
#define SMA_ONBOARD_MAX_RATE_HZ 100

// The standalone mode (fw_standalone.h) ends its program after this long at the latest, whatever
// the stored waveform says.
#ifndef SMA_STANDALONE_MAX_RUN_MS
#define SMA_STANDALONE_MAX_RUN_MS 300000UL
#endif

// 250000 baud divides 16 MHz exactly; 500 Hz x 36-byte frames need > 180 kbit/s.
#define SMA_BAUD 250000UL

// Timer1 fast PWM mode 14, TOP = ICR1: 16 MHz / 1024 = 15.6 kHz, three decades
// above the ~16 Hz corner of the RC low-pass that makes the analog drive.
#define SMA_PWM_TOP 1023

// No command can drive the PWM past this compare value. 512/1023 of 5 V is
// 2.5 V into the inverting stage, 10 V out of the supply (gain 4, thesis 7.2):
// enough for the 7 V full transformation, well short of the supply's 20 V.
#ifndef SMA_HARD_MAX_DUTY
#define SMA_HARD_MAX_DUTY 512
#endif

// No valid host frame for this long -> output 0 and an F,WDT report.
#define SMA_HOST_TIMEOUT_MS 300

#define SMA_DEFAULT_RATE_HZ 100
#define SMA_MIN_RATE_HZ 10
#define SMA_MAX_RATE_HZ 500
