/*
 * sma_simavr_host: runs the real SMA DAQ firmware ELF on simavr's ATmega328P and
 * bridges its UART0 to a pty (simavr parts/uart_pty.h), so the desktop serial
 * driver can talk to it exactly as to a board.
 *
 *   sma_simavr_host --elf sma_daq.elf [--speed S | --fast] [--loopback R_ohm]
 *
 * stdout: "PTY <path>" once the bridge is up, then replies to commands.
 * stdin (one command per line):
 *   adc <ch> <mV>   set an analog input (0..5000 mV)
 *   adcseq <ch> <mV> [<mV> ...]   up to 16 inputs that successive conversions of that
 *                   channel read in turn, cycling (set as each conversion starts, on simavr's
 *                   ADC trigger): simavr's ADC is noiseless, so this is how a test makes the
 *                   firmware average different readings; "adc" on the channel ends it
 *   duty?           -> "duty <OCR1A> <connected 0|1>"  (simavr 1.6 does not emulate
 *                      every Timer1 PWM mode on the pin, so the register is read)
 *   time?           -> "time <simulated seconds>"
 *   play            start the --plant table now (row i is applied i ms later)
 *   plant?          -> "plant <rows applied> <rows>"
 *   steps?          -> "steps <n> <mean cycles> <max cycles> <min cycles> <max gap cycles>
 *                   <first start> <last start>": the on-board estimator's steps, timed on pin 13
 *                   (PB5, high while a step runs, fw_onboard.h) by simavr's cycle counter; gap =
 *                   longest time between the starts of two steps; first/last: the cycles at which
 *                   the first and the latest finished step started (the sampling ticks between
 *                   them, less n, are the samples the board skipped)
 *   ram?            -> "ram <static bytes> <stack peak bytes>": .data + .bss from the ELF, and
 *                   the deepest the stack reached (RAM is painted before the firmware runs)
 *   quit            stop (the pty closes, as when a board is unplugged)
 * --speed S: simulated time runs S x real time (default 1, real time);
 * --fast: no throttling at all.
 * --plant FILE: a table of "t_ms mV0 mV1 mV2" lines (e.g. the plant simulator's V_T/2,
 *   V_SMA/2, laser), one per ms, fed to A0-A2 from "play" on (the last row holds after the end):
 *   the open-loop firmware-in-the-loop runs of the on-board estimator (tests/devices/support).
 * --strap-low <port><bit>: holds that input low from reset on, like a jumper to GND (e.g. D7:
 *   the firmware's standalone mode, fw_standalone.h).
 * SMA_SIMAVR_PROFILE=FILE (environment): a cycle profile of the on-board estimator's steps (while
 *   pin 13 is high), by function: a shadow call stack follows call/rcall/icall and interrupt entries
 *   and unwinds by the stack pointer; each instruction's cycles go to the function on top (exclusive)
 *   and to every function on the stack (inclusive). On each "steps?" (and at exit) FILE.<pid> gets "steps <n> <cycles>"
 *   then "<byte address> <exclusive> <inclusive> <calls>" per function; tools/simavr_host/
 *   profile_report.py names them from the ELF (docs/decisions.md 46).
 *   SMA_SIMAVR_PROFILE_MAX=N / SMA_SIMAVR_PROFILE_MIN=N (cycles): only the steps of at most / at
 *   least N cycles are profiled (e.g. 50000: the frozen steps of either form below it, the zone
 *   steps above; decision 66).
 * --loopback R: closes the loop like the thesis rig (7.2): the PWM average,
 *   low-passed (tau 10 ms), times the supply gain 4 is V_T across R0 = 5 ohm and
 *   the wire R; A0 = V_T/2, A1 = V_SMA/2 (7.4), A2 = laser 2.5 V.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <avr_adc.h>
#include <avr_ioport.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <uart_pty.h>

#define OCR1AL_ADDR 0x88
#define OCR1AH_ADDR 0x89
#define TCCR1A_ADDR 0x80
#define COM1A1_BIT 7

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_pendingAdc[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
static volatile int g_wantDuty = 0, g_wantTime = 0, g_quit = 0;
/* adcseq: per channel the inputs successive conversions read, cycling (g_lock). */
#define SEQ_MAX 16
static int g_seq[8][SEQ_MAX];
static int g_seqLen[8], g_seqPos[8];
static avr_irq_t* g_adcIrq[8];
/* --plant: rows of millivolts for A0..A2, one per ms; g_playFrom = cycle of row 0 (0: not playing). */
static int (*g_plant)[3] = NULL;
static long g_plantRows = 0, g_plantApplied = 0;
static volatile int g_wantPlay = 0, g_wantPlant = 0, g_wantSteps = 0, g_wantRam = 0;
static int g_playing = 0;
/* Step timing on PB5. */
static avr_cycle_count_t g_stepStart = 0, g_lastStepStart = 0, g_firstStepStart = 0, g_lastDoneStart = 0;
static unsigned long long g_stepCount = 0, g_stepSum = 0, g_stepMax = 0, g_stepMin = ~0ULL, g_stepGapMax = 0;
static avr_t* g_avr = NULL;

/* SMA_SIMAVR_PROFILE: the shadow call stack and the per-function sums (index: word address). */
#define PROF_WORDS 16384
#define PROF_DEPTH 64
static unsigned long long* g_profExcl = NULL, *g_profIncl = NULL, *g_profCalls = NULL;
static struct { unsigned func, sp; } g_profStack[PROF_DEPTH];
static int g_profDepth = 0;
static unsigned long long g_profStepCycles = 0, g_profSteps = 0;
/* The step under way, added to the sums above when it ends if it is at most g_profMax cycles. */
static unsigned long long* g_curExcl = NULL, *g_curIncl = NULL, *g_curCalls = NULL;
static unsigned long long g_curCycles = 0, g_profMax = ~0ULL, g_profMin = 0;

static unsigned stackPointer(const avr_t* avr) { return avr->data[R_SPL] | (avr->data[R_SPH] << 8); }
static unsigned flashWord(const avr_t* avr, unsigned pc) { return avr->flash[pc] | (avr->flash[pc + 1] << 8); }

/* The byte address a call at pc goes to, or 0 if the instruction there is not a call (rcall .+0,
 * gcc's way to reserve two bytes of stack, is not one). */
static unsigned callTarget(const avr_t* avr, unsigned pc) {
    const unsigned op = flashWord(avr, pc);
    if ((op & 0xFE0E) == 0x940E) return ((((op & 0x01F0) >> 3) | (op & 1)) << 16 | flashWord(avr, pc + 2)) * 2;
    if ((op & 0xF000) == 0xD000) {
        const int k = (op & 0x0800) ? (int)(op & 0x0FFF) - 0x1000 : (int)(op & 0x0FFF);
        return k == 0 ? 0 : (unsigned)((int)pc + 2 + 2 * k);
    }
    if (op == 0x9509) return (avr->data[30] | (avr->data[31] << 8)) * 2;
    return 0;
}

static void profPush(unsigned func, unsigned sp) {
    if (g_profDepth == PROF_DEPTH) return;
    g_profStack[g_profDepth].func = func / 2 % PROF_WORDS;
    g_profStack[g_profDepth].sp = sp;
    ++g_profDepth;
    if (g_stepStart != 0) ++g_curCalls[func / 2 % PROF_WORDS];
}

/* One instruction: its cycles to the stack as it was, then the stack as it is now. */
static void profileRun(avr_t* avr, unsigned pc, unsigned sp, avr_cycle_count_t before) {
    const unsigned long long c = avr->cycle - before;
    if (g_stepStart != 0 && g_profDepth > 0) {
        g_curCycles += c;
        g_curExcl[g_profStack[g_profDepth - 1].func] += c;
        for (int i = 0; i < g_profDepth; ++i) {
            int seen = 0;
            for (int j = 0; j < i; ++j) seen |= g_profStack[j].func == g_profStack[i].func;
            if (!seen) g_curIncl[g_profStack[i].func] += c;
        }
    }
    const unsigned spNow = stackPointer(avr);
    while (g_profDepth > 1 && g_profStack[g_profDepth - 1].sp < spNow) --g_profDepth;
    const unsigned target = callTarget(avr, pc);
    if (target && spNow <= sp - 2) profPush(target, sp - 2);
    if (avr->pc < 0x68 && spNow < sp && avr->pc != target) profPush(avr->pc, spNow); /* an interrupt */
}

/* The step that just ended: into the sums if it is short enough, then cleared. */
static void profileStepDone(unsigned long long stepCycles) {
    if (!g_curExcl) return;
    const int keep = stepCycles <= g_profMax && stepCycles >= g_profMin;
    for (unsigned w = 0; w < PROF_WORDS; ++w) {
        if (!g_curIncl[w] && !g_curCalls[w]) continue;
        if (keep) {
            g_profExcl[w] += g_curExcl[w];
            g_profIncl[w] += g_curIncl[w];
            g_profCalls[w] += g_curCalls[w];
        }
        g_curExcl[w] = g_curIncl[w] = g_curCalls[w] = 0;
    }
    if (keep) {
        g_profStepCycles += g_curCycles;
        ++g_profSteps;
    }
    g_curCycles = 0;
}

static void profileWrite(const char* base) {
    char path[512];
    snprintf(path, sizeof path, "%s.%d", base, (int)getpid());
    FILE* f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "steps %llu %llu\n", g_profSteps, g_profStepCycles);
    for (unsigned w = 0; w < PROF_WORDS; ++w)
        if (g_profIncl[w]) fprintf(f, "%u %llu %llu %llu\n", w * 2, g_profExcl[w], g_profIncl[w], g_profCalls[w]);
    fclose(f);
}

static void onStepPin(struct avr_irq_t* irq, uint32_t value, void* param) {
    (void)irq;
    (void)param;
    if (value) {
        if (g_lastStepStart != 0 && g_avr->cycle - g_lastStepStart > g_stepGapMax) g_stepGapMax = g_avr->cycle - g_lastStepStart;
        g_stepStart = g_lastStepStart = g_avr->cycle;
        if (g_firstStepStart == 0) g_firstStepStart = g_avr->cycle;
        return;
    }
    if (g_stepStart == 0) return;
    const unsigned long long c = g_avr->cycle - g_stepStart;
    g_lastDoneStart = g_stepStart; /* the start of the latest step counted in n */
    g_stepStart = 0;
    ++g_stepCount;
    profileStepDone(c);
    if (getenv("SMA_SIMAVR_PULSES")) fprintf(stderr, "pulse %llu\n", c);
    g_stepSum += c;
    if (c > g_stepMax) g_stepMax = c;
    if (c < g_stepMin) g_stepMin = c;
}

static int loadPlant(const char* path) {
    FILE* f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "sma_simavr_host: cannot read --plant %s\n", path);
        return -1;
    }
    long cap = 0;
    char line[128];
    int lineNo = 0;
    while (fgets(line, sizeof line, f)) {
        ++lineNo;
        long t;
        int a, b, c;
        if (line[0] == '#' || line[0] == '\n') continue;
        if (sscanf(line, "%ld %d %d %d", &t, &a, &b, &c) != 4) {
            fprintf(stderr, "sma_simavr_host: %s:%d: expected \"t_ms mV0 mV1 mV2\"\n", path, lineNo);
            fclose(f);
            return -1;
        }
        if (g_plantRows == cap) {
            cap = cap ? 2 * cap : 4096;
            g_plant = realloc(g_plant, (size_t)cap * sizeof *g_plant);
        }
        g_plant[g_plantRows][0] = a < 0 ? 0 : a;
        g_plant[g_plantRows][1] = b < 0 ? 0 : b;
        g_plant[g_plantRows][2] = c < 0 ? 0 : c;
        ++g_plantRows;
    }
    fclose(f);
    return 0;
}

/* simavr raises ADC_IRQ_OUT_TRIGGER with the mux when a conversion starts; the result is
 * computed from the input when the firmware reads ADCL, so an input set here is what it reads. */
static void onConversionStart(struct avr_irq_t* irq, uint32_t value, void* param) {
    (void)irq;
    (void)param;
    union {
        avr_adc_mux_t mux;
        uint32_t v;
    } e = {.v = value};
    if (e.mux.kind != ADC_MUX_SINGLE || e.mux.src >= 8) return;
    const int ch = e.mux.src;
    pthread_mutex_lock(&g_lock);
    if (g_seqLen[ch] > 0) {
        const int mv = g_seq[ch][g_seqPos[ch]];
        g_seqPos[ch] = (g_seqPos[ch] + 1) % g_seqLen[ch];
        avr_raise_irq(g_adcIrq[ch], (uint32_t)mv);
    }
    pthread_mutex_unlock(&g_lock);
}

static void* stdinThread(void* arg) {
    (void)arg;
    char line[128];
    while (fgets(line, sizeof line, stdin)) {
        int ch, mv;
        pthread_mutex_lock(&g_lock);
        int v[SEQ_MAX], got = 0, off = 0;
        if (sscanf(line, "adcseq %d%n", &ch, &off) == 1 && ch >= 0 && ch < 8) {
            const char* p = line + off;
            int used;
            while (got < SEQ_MAX && sscanf(p, "%d%n", &v[got], &used) == 1) {
                v[got] = v[got] < 0 ? 0 : v[got];
                ++got;
                p += used;
            }
            for (int i = 0; i < got; ++i) g_seq[ch][i] = v[i];
            g_seqLen[ch] = got;
            g_seqPos[ch] = 0;
        } else if (sscanf(line, "adc %d %d", &ch, &mv) == 2 && ch >= 0 && ch < 8) {
            g_pendingAdc[ch] = mv < 0 ? 0 : mv;
            g_seqLen[ch] = 0;
        }
        else if (strncmp(line, "duty?", 5) == 0) g_wantDuty = 1;
        else if (strncmp(line, "time?", 5) == 0) g_wantTime = 1;
        else if (strncmp(line, "quit", 4) == 0) g_quit = 1;
        else if (strncmp(line, "play", 4) == 0) g_wantPlay = 1;
        else if (strncmp(line, "plant?", 6) == 0) g_wantPlant = 1;
        else if (strncmp(line, "steps?", 6) == 0) g_wantSteps = 1;
        else if (strncmp(line, "ram?", 4) == 0) g_wantRam = 1;
        else fprintf(stderr, "sma_simavr_host: unknown command: %s", line);
        pthread_mutex_unlock(&g_lock);
    }
    g_quit = 1; /* stdin closed: the test that drove us is gone */
    return NULL;
}

static double nowSeconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void onSignal(int s) { (void)s; g_quit = 1; }

int main(int argc, char** argv) {
    const char* elf = NULL;
    double speed = 1.0;
    double loopbackR = -1.0;
    char strapPort = 0;
    int strapBit = -1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--elf") && i + 1 < argc) elf = argv[++i];
        else if (!strcmp(argv[i], "--speed") && i + 1 < argc) speed = atof(argv[++i]);
        else if (!strcmp(argv[i], "--fast")) speed = 0.0;
        else if (!strcmp(argv[i], "--loopback") && i + 1 < argc) loopbackR = atof(argv[++i]);
        else if (!strcmp(argv[i], "--strap-low") && i + 1 < argc) {
            const char* p = argv[++i];
            if (p[0] < 'B' || p[0] > 'D' || p[1] < '0' || p[1] > '7' || p[2]) {
                fprintf(stderr, "sma_simavr_host: --strap-low wants a pin like D7 (port B-D, bit 0-7), got %s\n", p);
                return 2;
            }
            strapPort = p[0];
            strapBit = p[1] - '0';
        }
        else if (!strcmp(argv[i], "--plant") && i + 1 < argc) {
            if (loadPlant(argv[++i]) != 0) return 2;
        } else {
            fprintf(stderr, "usage: %s --elf FILE [--speed S | --fast] [--loopback R_ohm] [--plant FILE] [--strap-low PIN]\n",
                    argv[0]);
            return 2;
        }
    }
    if (!elf) {
        fprintf(stderr, "sma_simavr_host: --elf is required\n");
        return 2;
    }
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(elf, &fw) != 0) {
        fprintf(stderr, "sma_simavr_host: cannot read firmware %s\n", elf);
        return 1;
    }
    avr_t* avr = avr_make_mcu_by_name("atmega328p");
    if (!avr) {
        fprintf(stderr, "sma_simavr_host: simavr has no atmega328p core\n");
        return 1;
    }
    avr_init(avr);
    avr->frequency = 16000000;
    avr->vcc = avr->avcc = avr->aref = 5000;
    avr_load_firmware(avr, &fw);
    const unsigned staticEnd = 0x100 + fw.datasize + fw.bsssize;
    g_avr = avr;
    avr->log = LOG_ERROR;

    static uart_pty_t pty;
    uart_pty_init(avr, &pty);
    uart_pty_connect(&pty, '0');
    printf("PTY %s\n", pty.pty.slavename);
    fflush(stdout);

    signal(SIGTERM, onSignal);
    signal(SIGINT, onSignal);
    signal(SIGPIPE, SIG_IGN);
    pthread_t reader;
    pthread_create(&reader, NULL, stdinThread, NULL);

    avr_irq_t* adcIrq[8];
    for (int i = 0; i < 8; ++i) g_adcIrq[i] = adcIrq[i] = avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + i);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER), onConversionStart, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), 5), onStepPin, NULL);

    avr_irq_t* strap = strapBit >= 0 ? avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(strapPort), strapBit) : NULL;
    if (strap) avr_raise_irq(strap, 0);
    const double t0 = nowSeconds();
    const avr_cycle_count_t slice = 16000; /* 1 ms of simulated time */
    avr_cycle_count_t nextSlice = slice;
    double vLowPass = 0.0;
    if (loopbackR > 0) {
        avr_raise_irq(adcIrq[2], 2500);
    }
    int state = cpu_Running;
    const char* profile = getenv("SMA_SIMAVR_PROFILE");
    if (profile) {
        g_profExcl = calloc(PROF_WORDS, sizeof *g_profExcl);
        g_profIncl = calloc(PROF_WORDS, sizeof *g_profIncl);
        g_profCalls = calloc(PROF_WORDS, sizeof *g_profCalls);
        g_curExcl = calloc(PROF_WORDS, sizeof *g_curExcl);
        g_curIncl = calloc(PROF_WORDS, sizeof *g_curIncl);
        g_curCalls = calloc(PROF_WORDS, sizeof *g_curCalls);
        const char* maxCycles = getenv("SMA_SIMAVR_PROFILE_MAX");
        if (maxCycles) g_profMax = strtoull(maxCycles, NULL, 10);
        const char* minCycles = getenv("SMA_SIMAVR_PROFILE_MIN");
        if (minCycles) g_profMin = strtoull(minCycles, NULL, 10);
        profPush(0, stackPointer(avr)); /* reset: main and everything it calls */
    }
    while (!g_quit && state != cpu_Done && state != cpu_Crashed) {
        if (profile) {
            const unsigned pc = avr->pc, sp = stackPointer(avr);
            const avr_cycle_count_t before = avr->cycle;
            state = avr_run(avr);
            profileRun(avr, pc, sp, before);
        } else {
            state = avr_run(avr);
        }
        if (avr->cycle < nextSlice) continue;
        nextSlice += slice;
        /* A jumper: each ms, so a pull-up the firmware sets cannot lift it (it reads after 3 ms). */
        if (strap) avr_raise_irq(strap, 0);
        if (nextSlice == 2 * slice) {
            /* 1 ms in, the C runtime is done: paint the RAM between .bss and the stack (less a margin
             * for the frames live now), so "ram?" finds the deepest the stack reaches from here on. */
            const unsigned sp = avr->data[0x5D] | (avr->data[0x5E] << 8);
            for (unsigned a = staticEnd; a + 64 < sp; ++a) avr->data[a] = 0xA5;
        }

        const unsigned ocr = avr->data[OCR1AL_ADDR] | (avr->data[OCR1AH_ADDR] << 8);
        const int connected = (avr->data[TCCR1A_ADDR] >> COM1A1_BIT) & 1;
        if (loopbackR > 0) {
            const double vPwm = connected ? 5.0 * ocr / 1024.0 : 0.0;
            vLowPass += (vPwm - vLowPass) * (0.001 / 0.010);
            const double vT = 4.0 * vLowPass;
            const double vSma = vT * loopbackR / (loopbackR + 5.0);
            avr_raise_irq(adcIrq[0], (uint32_t)(vT / 2.0 * 1000.0));
            avr_raise_irq(adcIrq[1], (uint32_t)(vSma / 2.0 * 1000.0));
        }
        pthread_mutex_lock(&g_lock);
        if (g_wantPlay) {
            g_playing = g_plantRows > 0;
            g_plantApplied = 0;
            g_wantPlay = 0;
        }
        if (g_playing) {
            const long row = g_plantApplied < g_plantRows ? g_plantApplied : g_plantRows - 1;
            for (int c = 0; c < 3; ++c) avr_raise_irq(adcIrq[c], (uint32_t)g_plant[row][c]);
            if (g_plantApplied < g_plantRows) ++g_plantApplied;
        }
        if (g_wantPlant) {
            printf("plant %ld %ld\n", g_plantApplied, g_plantRows);
            fflush(stdout);
            g_wantPlant = 0;
        }
        if (g_wantSteps) {
            printf("steps %llu %.1f %llu %llu %llu %llu %llu\n", g_stepCount, g_stepCount ? (double)g_stepSum / g_stepCount : 0.0,
                   g_stepMax, g_stepCount ? g_stepMin : 0ULL, g_stepGapMax, (unsigned long long)g_firstStepStart,
                   (unsigned long long)g_lastDoneStart);
            fflush(stdout);
            g_wantSteps = 0;
            if (profile) profileWrite(profile);
        }
        if (g_wantRam) {
            unsigned a = staticEnd;
            while (a <= 0x8FF && avr->data[a] == 0xA5) ++a;
            printf("ram %u %u\n", staticEnd - 0x100, 0x8FF - a + 1);
            fflush(stdout);
            g_wantRam = 0;
        }
        for (int i = 0; i < 8; ++i)
            if (g_pendingAdc[i] >= 0) {
                avr_raise_irq(adcIrq[i], (uint32_t)g_pendingAdc[i]);
                g_pendingAdc[i] = -1;
            }
        if (g_wantDuty) {
            printf("duty %u %d\n", ocr, connected);
            fflush(stdout);
            g_wantDuty = 0;
        }
        if (g_wantTime) {
            printf("time %.6f\n", (double)avr->cycle / avr->frequency);
            fflush(stdout);
            g_wantTime = 0;
        }
        pthread_mutex_unlock(&g_lock);

        if (speed > 0) {
            const double ahead = (double)avr->cycle / avr->frequency / speed - (nowSeconds() - t0);
            if (ahead > 0.0005) {
                struct timespec ts = {0, (long)(ahead * 1e9)};
                nanosleep(&ts, NULL);
            }
        }
    }
    uart_pty_stop(&pty);
    if (profile) profileWrite(profile);
    if (state == cpu_Crashed) {
        fprintf(stderr, "sma_simavr_host: firmware crashed at pc 0x%x\n", avr->pc);
        return 1;
    }
    return 0;
}
