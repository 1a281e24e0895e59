#!/usr/bin/env python3
"""Names a SMA_SIMAVR_PROFILE cycle profile (tools/simavr_host/simavr_host.c) from the firmware ELF.

  SMA_SIMAVR_PROFILE=/tmp/prof build/tests/devices/smaonboard-bench thesis-full
  python3 tools/simavr_host/profile_report.py build/devices/firmware/sma_daq.elf /tmp/prof.<pid> [top]

Prints per function the cycles per step inclusive (with what it calls) and exclusive (its own
instructions), the calls per step, and the share of the step; the float routines of avr-libc
(__addsf3, __mulsf3, ...) show where the float operations are spent (docs/decisions.md 46).
"""
import subprocess
import sys


def symbols(elf):
    out = subprocess.run(["avr-nm", "-C", elf], capture_output=True, text=True, check=True).stdout
    names = {}
    for line in out.splitlines():
        parts = line.split(None, 2)
        if len(parts) == 3 and parts[1].lower() in "tw":
            names.setdefault(int(parts[0], 16), parts[2])
    return names


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    names = symbols(sys.argv[1])
    top = int(sys.argv[3]) if len(sys.argv) > 3 else 40
    rows = []
    steps = cycles = 0
    with open(sys.argv[2]) as f:
        for line in f:
            p = line.split()
            if p[0] == "steps":
                steps, cycles = int(p[1]), int(p[2])
                continue
            addr, excl, incl, calls = (int(x) for x in p)
            rows.append((incl, excl, calls, names.get(addr, "0x%x" % addr)))
    if steps == 0:
        sys.exit("no steps in the profile")
    print("steps %d, %.0f cycles per step (%.3f ms at 16 MHz)" % (steps, cycles / steps, cycles / steps / 16e3))
    print("%10s %10s %8s %6s  %s" % ("incl/step", "excl/step", "calls", "incl%", "function"))
    for incl, excl, calls, name in sorted(rows, reverse=True)[:top]:
        print("%10.0f %10.0f %8.2f %6.1f  %s" % (incl / steps, excl / steps, calls / steps, 100.0 * incl / cycles, name[:90]))


if __name__ == "__main__":
    main()
