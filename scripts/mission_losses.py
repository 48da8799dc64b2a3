#!/usr/bin/python3
"""Where simulated missions lose the person, from kestrel_replay's truth.csv files.

    scripts/mission_losses.py DIR [DIR ...]

Each DIR holds a truth.csv (`kestrel_sim --log M.klog`, then `kestrel_replay M.klog --csv DIR`).
Prints (1) the seconds the vehicle was 3 m or more from the person (what r_t misses), by tracker
state and with the person in view or not, and (2) every loss of sight that led to a
re-location: where the person was, seen from the vehicle, at the first sample they were no
longer in view (distance, bearing from the heading, elevation from level flight). The vehicle's
tilt is not in the file, so an elevation near the cameras' vertical half-angle (35 degrees by
default) means "at or past the edge of the view".
"""
import csv
import math
import statistics
import sys
from collections import defaultdict

SAMPLE_S = 0.1  # truth samples are 10 Hz
TRACKING_DISTANCE_M = 3.0


def read(directory):
    with open(f"{directory}/truth.csv", newline="") as f:
        return list(csv.DictReader(f))


def geometry(row):
    dx = float(row["target_x"]) - float(row["uav_x"])
    dy = float(row["target_y"]) - float(row["uav_y"])
    dz = float(row["target_z"]) - float(row["uav_z"])
    distance = math.hypot(dx, dy)
    bearing = math.atan2(dy, dx) - float(row["yaw"])
    bearing = math.degrees(math.atan2(math.sin(bearing), math.cos(bearing)))
    elevation = math.degrees(math.atan2(dz, distance))
    return distance, bearing, elevation


def main(directories):
    far = defaultdict(lambda: [0.0, 0.0])  # state -> [seconds far, of them in view]
    losses = []
    flown = 0.0
    for directory in directories:
        rows = read(directory)
        flown += SAMPLE_S * len(rows)
        for k, row in enumerate(rows):
            if float(row["distance_m"]) >= TRACKING_DISTANCE_M:
                far[row["state"]][0] += SAMPLE_S
                far[row["state"]][1] += SAMPLE_S * (row["target_visible"] == "1")
            if k > 0 and row["state"] == "RELOCATING" and rows[k - 1]["state"] == "TRACKING":
                first_unseen = k
                while first_unseen > 0 and rows[first_unseen - 1]["target_visible"] == "0":
                    first_unseen -= 1
                losses.append((directory, float(rows[first_unseen]["t_s"]),
                               *geometry(rows[first_unseen])))
    total_far = sum(v[0] for v in far.values())
    print(f"{len(directories)} missions, {flown:.1f} s flown, {total_far:.1f} s at "
          f">= {TRACKING_DISTANCE_M:g} m ({100 * total_far / max(flown, 1e-9):.1f} % of the time)")
    for state, (seconds, visible) in sorted(far.items(), key=lambda kv: -kv[1][0]):
        print(f"  {state:<16} {seconds:6.1f} s far, {visible:6.1f} s of it with the person in view")
    print(f"{len(losses)} losses of sight that led to a re-location")
    if not losses:
        return
    bands = [(0.0, 1.0), (1.0, 3.0), (3.0, math.inf)]
    for low, high in bands:
        band = [x for x in losses if low <= x[2] < high]
        if not band:
            continue
        elevations = [x[4] for x in band]
        behind = sum(abs(x[3]) > 105.0 for x in band)
        print(f"  person {low:g}-{high:g} m away: {len(band)}; elevation median "
              f"{statistics.median(elevations):.0f} deg (range {min(elevations):.0f} to "
              f"{max(elevations):.0f}); {behind} more than 105 deg off the heading")
    for directory, t, distance, bearing, elevation in losses:
        print(f"    {directory} t {t:5.1f} s: {distance:4.2f} m, bearing {bearing:4.0f} deg, "
              f"elevation {elevation:4.0f} deg")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
