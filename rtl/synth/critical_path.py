#!/usr/bin/env python3
"""The processor clock's critical path of a nextpnr-ice40 or nextpnr-ecp5 log, condensed for docs/rtl.md: the
unit or register of each cell on the path (nextpnr's and Yosys's generated suffixes cut, the
synthesis wrapper's prefix dropped), consecutive cells of one unit merged, each with the path's
total delay in ns at its last cell."""
import re
import sys

lines = open(sys.argv[1]).read().splitlines()
starts = [i for i, l in enumerate(lines) if "Critical path report for clock" in l]
if not starts:
    print("(no critical path in the log)")
    sys.exit(0)
out = []
for l in lines[starts[-1] + 1:]:
    if "Critical path report" in l or "Max frequency" in l:
        break
    # nextpnr 0.4: "delay total Source NAME"; 0.11 puts the kind first ("logic", "clk-to-q").
    m = re.match(r"Info:\s+(?:[a-z-]+\s+)?([\d.]+)\s+([\d.]+)\s+Source\s+(\S+)", l)
    if not m:
        continue
    name = re.sub(r"^g_(processor|pipeline)\.u_unit\.", "", m.group(3))
    name = re.split(r"_SB_|_TRELLIS|_LUT4|_PFUMX|_L6MUX|_CCU2|_MULT18|_ALU54|_DP16|\$|_DFF|\.O$|\.COUT$|\.Q$|\.F$|\.OFX$", name)[0]
    name = re.sub(r"\[\d+\]$", "", name) or "(logic)"   # bit indices, not g_proc[i]
    if out and out[-1][0] == name:
        out[-1][1] = m.group(2)
    else:
        out.append([name, m.group(2)])
print(" → ".join(f"`{n}` {t}" for n, t in out))
