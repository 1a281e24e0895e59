#!/usr/bin/env python3
"""What the firmware's ADC averaging and the sensing voltage (drive.sense_voltage_V) buy on the
simulated rig: runs `smasense-cli run` on variants of resources/rigs/simulated.json and scores
each recording with `smasense-cli estimate --in REC --json` (displacement RMSE against the
simulated laser, delta_meas_mm). The table of docs/devices.md ("Sensing voltage").

    python3 scripts/sense_voltage_figures.py [--seeds 1,2,3] [--waveform square-10s] [--filter selfsense]
                                             [--wire-h-scale 0.9] [--cli build/app/smasense-cli]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (label, simulation.adc_averaging, drive.sense_voltage_V)
CASES = [
    ("1 conversion (firmware 1.0), no sensing", False, 0.0),
    ("averaged, no sensing", True, 0.0),
    ("averaged, sensing 1.0 V", True, 1.0),
    ("averaged, sensing 1.5 V", True, 1.5),
    ("averaged, sensing 2.0 V", True, 2.0),
]


def run_case(cli, tmp, averaging, sense, seed, args):
    with open(os.path.join(ROOT, "resources", "rigs", "simulated.json")) as f:
        rig = json.load(f)
    rig["simulation"]["adc_averaging"] = averaging
    rig["simulation"]["seed"] = seed
    rig["drive"]["sense_voltage_V"] = sense
    rig["simulation"]["h_scale"] = args.wire_h_scale  # a wire that is not the filter's model
    name = f"a{int(averaging)}-s{sense}-seed{seed}"
    rig_path = os.path.join(tmp, name + ".json")
    with open(rig_path, "w") as f:
        json.dump(rig, f)
    rec = os.path.join(tmp, name + ".csv")
    cmd = [cli, "run", "--rig", rig_path, "--waveform", args.waveform, "--filter", args.filter,
           "--as-fast-as-possible", "--out", rec]
    subprocess.run(cmd, check=True, capture_output=True)
    out = subprocess.run([cli, "estimate", "--in", rec, "--filter", args.filter, "--json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)["filters"][args.filter]["rmse_mm"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--waveform", default="square-10s")
    ap.add_argument("--filter", default="selfsense")
    ap.add_argument("--wire-h-scale", type=float, default=1.0)
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "app", "smasense-cli"))
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    print(f"{args.waveform}, filter {args.filter}, wire h x{args.wire_h_scale}, seeds {seeds}: "
          "displacement RMSE vs the laser (mm)")
    with tempfile.TemporaryDirectory() as tmp:
        for label, averaging, sense in CASES:
            r = [run_case(args.cli, tmp, averaging, sense, s, args) for s in seeds]
            print(f"  {label:42s} mean {statistics.mean(r):.4f}  per seed " + " ".join(f"{x:.4f}" for x in r))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
