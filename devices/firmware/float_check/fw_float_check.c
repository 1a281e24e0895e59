/* fw_float_check: the firmware's float routines (sma_daq/fw_fastfloat.S) against avr-libc's, in simavr.
 *
 * Linked like the firmware (-Wl,--wrap=__mulsf3,--wrap=__addsf3,--wrap=__subsf3), so __wrap___mulsf3
 * is the fast routine and __real___mulsf3 avr-libc's. For pseudo-random operand pairs (random bit
 * patterns over every exponent, pairs of close exponents for the adds' cancellations and the
 * multiplies' range ends, and the special values) it compares the two results bit for bit and prints
 *   FWFLOAT <op> n=<pairs> mismatches=<m> underflows=<u> fast_cycles=<c> libc_cycles=<c>
 * per operation over the UART (simavr prints it), then sleeps with interrupts off (simavr stops).
 * underflows: adds whose avr-libc result is a denormal, where the fast routine returns a signed zero
 * by design (fw_fastfloat.S); they are not mismatches. Cycles: Timer1 at the CPU clock around one call,
 * less the same around an empty function, mean over the kind-1 pairs (normal operands about 1). tests/devices/simavr_fastfloat_test.cpp runs it. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

float __wrap___mulsf3(float, float);
float __real___mulsf3(float, float);
float __wrap___addsf3(float, float);
float __real___addsf3(float, float);
float __wrap___subsf3(float, float);
float __real___subsf3(float, float);
typedef float (*Op)(float, float);

static int put(char c, FILE* f) {
    (void)f;
    while (!(UCSR0A & _BV(UDRE0))) {
    }
    UDR0 = c;
    return 0;
}
static FILE g_out = FDEV_SETUP_STREAM(put, NULL, _FDEV_SETUP_WRITE);

static uint32_t g_seed = 12345u;
static uint32_t rnd(void) {  /* xorshift32 */
    g_seed ^= g_seed << 13;
    g_seed ^= g_seed >> 17;
    g_seed ^= g_seed << 5;
    return g_seed;
}
static float fromBits(uint32_t u) {
    float f;
    memcpy(&f, &u, 4);
    return f;
}
static uint32_t bitsOf(float f) {
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}
static const uint32_t kSpecial[] = {0x00000000ul, 0x80000000ul, 0x7F800000ul, 0xFF800000ul, 0x7FC00000ul,
                                    0x00000001ul, 0x807FFFFFul, 0x00800000ul, 0x7F7FFFFFul, 0x3F800000ul,
                                    0xBF800000ul, 0x3F7FFFFFul, 0x3F800001ul, 0x00FFFFFFul, 0x7F000000ul};
#define N_SPECIAL (sizeof kSpecial / sizeof kSpecial[0])

/* Operand pair i of kind: 0 random bits, 1 exponents within +-16 of each other about 1, 2 close magnitudes
 * (cancellation), 3 a special value against a random one, 4 the multiply's exponent range ends. */
static void pair(uint8_t kind, uint32_t* a, uint32_t* b) {
    uint32_t r = rnd(), s = rnd();
    switch (kind) {
    case 0:
        *a = r;
        *b = s;
        break;
    case 1: {
        uint32_t ea = 97 + (r >> 24) % 60, eb = ea + (s >> 27) - 16; /* ~1e-9 ... 1e9, the filter's */
        *a = (r & 0x807FFFFFul) | (ea << 23);
        *b = (s & 0x807FFFFFul) | ((eb & 0xFF) << 23);
        break;
    }
    case 2:
        *a = r;
        *b = (r ^ 0x80000000ul) + ((int32_t)(s & 0xFF) - 128) + ((s & 0x100) ? 0x00800000ul : 0);
        break;
    case 3:
        *a = kSpecial[(r >> 8) % N_SPECIAL];
        *b = (s & 1) ? s : kSpecial[(s >> 8) % N_SPECIAL];
        break;
    default: {
        uint32_t ea = (r >> 24), eb = (uint32_t)(253 + 128) - ea - (s >> 29);
        if (s & 0x10) eb = 127 + 1 - ea + (s >> 29);
        *a = (r & 0x807FFFFFul) | ((ea & 0xFF) << 23);
        *b = (s & 0x807FFFFFul) | ((eb & 0xFF) << 23);
        break;
    }
    }
}

static uint8_t isNan(uint32_t u) { return (u & 0x7F800000ul) == 0x7F800000ul && (u & 0x007FFFFFul) != 0; }
static uint8_t isDenormal(uint32_t u) { return (u & 0x7F800000ul) == 0 && (u & 0x007FFFFFul) != 0; }

/* The cycles of one call, less those of the same timing around an empty function. */
static float empty(float a, float b) {
    (void)b;
    return a;
}
static uint16_t timed(Op f, float a, float b, volatile float* out) {
    TCNT1 = 0;
    *out = f(a, b);
    return TCNT1;
}

static void check(const char* name, Op fast, Op libc, uint16_t n) {
    uint32_t mismatches = 0, underflows = 0, fastCycles = 0, libcCycles = 0, timedN = 0;
    volatile float sink;
    for (uint16_t i = 0; i < n; ++i) {
        for (uint8_t kind = 0; kind < 5; ++kind) {
            uint32_t a, b;
            pair(kind, &a, &b);
            const uint32_t x = bitsOf(fast(fromBits(a), fromBits(b))), y = bitsOf(libc(fromBits(a), fromBits(b)));
            if (x == y || (isNan(x) && isNan(y))) {
                /* the same (a NaN's payload is not: avr-libc's depends on the operands' order) */
            } else if (isDenormal(y) && (x & 0x7FFFFFFFul) == 0) {
                ++underflows;
            } else {
                ++mismatches;
                if (mismatches <= 5) printf("FWFLOAT %s mismatch %08lx %08lx fast %08lx libc %08lx\n", name, a, b, x, y);
            }
            if (kind == 1) { /* timing on normal operands, the filter's */
                const uint16_t base = timed(empty, fromBits(a), fromBits(b), &sink);
                fastCycles += timed(fast, fromBits(a), fromBits(b), &sink) - base;
                libcCycles += timed(libc, fromBits(a), fromBits(b), &sink) - base;
                ++timedN;
            }
        }
    }
    printf("FWFLOAT %s n=%lu mismatches=%lu underflows=%lu fast_cycles=%lu libc_cycles=%lu\n", name,
           (unsigned long)n * 5, mismatches, underflows, fastCycles / timedN, libcCycles / timedN);
}

int main(void) {
    UCSR0B = _BV(TXEN0);
    stdout = &g_out;
    TCCR1A = 0;
    TCCR1B = _BV(CS10); /* Timer1 at the CPU clock */
    const uint16_t n = 20000;
    check("mul", __wrap___mulsf3, __real___mulsf3, n);
    check("add", __wrap___addsf3, __real___addsf3, n);
    check("sub", __wrap___subsf3, __real___subsf3, n);
    printf("FWFLOAT done\n");
    cli();
    sleep_cpu();
    return 0;
}
