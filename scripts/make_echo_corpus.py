#!/usr/bin/env python3
"""Regenerates the seed corpus of the Cyberware echo fuzzer (test/fuzz/corpus_cyberware).

The seeds are tiny synthetic echo files written from the format rules (portable ASCII
header, big-endian int16 table, longitude-major): a valid cylindrical and Cartesian grid,
voids, a data window, CRLF lines, and broken variants (truncated table, no DATA=, wrong
magic, huge NLT/NLG, bad values). Usage: scripts/make_echo_corpus.py [output_dir]
"""
import os
import struct
import sys

MAGIC = b"Cyberware Digitizer Data\n"


def header(keys, eol=b"\n", data=b"DATA="):
    out = MAGIC if eol == b"\n" else MAGIC[:-1] + eol
    for k, v in keys:
        out += k.encode() + b"=" + str(v).encode() + eol
    return out + data + eol


def table(nlt, nlg, value):
    out = b""
    for lg in range(nlg):
        for lt in range(nlt):
            out += struct.pack(">h", value(lt, lg))
    return out


def base_keys(nlt=4, nlg=5, space="CYLINDRICAL", window=(1, 2, 1, 3)):
    keys = [("NAME", "seed"), ("DATE", "2024"), ("SPACE", space), ("NLG", nlg),
            ("LGINCR", 1256637 if space == "CYLINDRICAL" else 500), ("NLT", nlt),
            ("LTINCR", 800), ("RSHIFT", 3), ("LGSHIFT", 0)]
    if window:
        keys += [("LTMIN", window[0]), ("LTMAX", window[1]),
                 ("LGMIN", window[2]), ("LGMAX", window[3])]
    return keys


def values(lt, lg):
    return -32768 if (lt, lg) == (2, 2) else 10000 + 100 * lg + lt


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "test", "fuzz", "corpus_cyberware")
    os.makedirs(out_dir, exist_ok=True)
    valid = header(base_keys()) + table(4, 5, values)
    seeds = {
        "valid_cylindrical": valid,
        "valid_cartesian": header(base_keys(space="CARTESIAN")) + table(4, 5, values),
        "valid_no_window": header(base_keys(window=None)) + table(4, 5, values),
        "valid_1x1": header(base_keys(1, 1, window=None)) + table(1, 1, lambda lt, lg: 7),
        "valid_all_void": header(base_keys()) + table(4, 5, lambda lt, lg: -32768),
        "valid_crlf_trailing": header(base_keys(), eol=b"\r\n") + table(4, 5, values) + b"xx",
        "valid_negative": header(base_keys()) + table(4, 5, lambda lt, lg: -32767 + lt),
        "truncated_table": valid[:-3],
        "truncated_header": valid[:60],
        "no_data_line": header(base_keys(), data=b"NOTDATA"),
        "data_with_value": header(base_keys(), data=b"DATA=1") + table(4, 5, values),
        "wrong_magic": b"Cyberware Digitiser Data\n" + valid[len(MAGIC):],
        "old_binary_header": b"\0\0\0\0\0\0\0\x7a" + b"\0" * 120,
        "huge_grid": header(base_keys(32767, 32767, window=None)) + table(4, 5, values),
        "bad_number": header(base_keys()[:5] + [("NLT", "4x")] + base_keys()[6:]) +
                      table(4, 5, values),
        "missing_rshift": header([kv for kv in base_keys() if kv[0] != "RSHIFT"]) +
                          table(4, 5, values),
        "window_outside": header(base_keys(window=(0, 9, 0, 4))) + table(4, 5, values),
        "bilateral": header(base_keys(space="BILATERAL")) + table(4, 5, values),
        "empty": b"",
    }
    for name, data in seeds.items():
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)
    print(f"wrote {len(seeds)} seeds to {out_dir}")


if __name__ == "__main__":
    main()
