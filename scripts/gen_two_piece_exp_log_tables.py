#!/usr/bin/env -S /usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
# Prints the tables of src/solvers/two_piece_exp_log.hpp, computed with 60 digits of decimal.
import decimal
import struct

decimal.getcontext().prec = 60
D = decimal.Decimal


def nearest_double(v):
    """The double nearest v (float() of a Decimal rounds correctly)."""
    return float(v)


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


N_EXP = 128
print("// 2^(j/128) = hi_j (1 + tail_j): the bits of hi_j minus j << 45, and tail_j.")
print("inline constexpr ExpEntry kExpTable[kExpTableSize] = {")
for j in range(N_EXP):
    v = (D(2) ** (D(j) / D(N_EXP)))
    hi = nearest_double(v)
    tail = nearest_double((v - D(hi)) / D(hi))
    b = (bits(hi) - (j << 45)) & 0xFFFFFFFFFFFFFFFF
    print(f"    {{{tail.hex()}, 0x{b:016x}ULL}},")
print("};")

N_LOG = 128
print("// log(1 + j/128) = hi_j + lo_j for j = 0..128.")
print("inline constexpr LogEntry kLogTable[kLogTableSize] = {")
for j in range(N_LOG + 1):
    v = (D(1) + D(j) / D(N_LOG)).ln()
    hi = nearest_double(v)
    lo = nearest_double(v - D(hi))
    print(f"    {{{hi.hex()}, {lo.hex()}}},")
print("};")
