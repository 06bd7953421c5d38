#!/usr/bin/env python3
"""docs/stability.md's table of bad command lines, made from tests/regression/bad_inputs.tsv (the
one source: the test runs the same rows). Writes the table between the markers
<!-- bad-inputs:begin --> and <!-- bad-inputs:end -->; with --check it only compares and exits 1
when the document is out of date."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TSV = os.path.join(HERE, "bad_inputs.tsv")
DOC = os.path.join(HERE, "..", "..", "docs", "stability.md")
BEGIN, END = "<!-- bad-inputs:begin -->", "<!-- bad-inputs:end -->"


def table():
    groups = {}  # (program, fragment) -> [argument lists]
    order = []
    n = 0
    with open(TSV) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            prog, status, frag, *args = line.split("\t")
            key = (prog, frag, status)
            if key not in groups:
                groups[key] = []
                order.append(key)
            groups[key].append(" ".join(a if a else '""' for a in args))
            n += 1
    out = [f"{n} bad command lines ({len(order)} kinds), each refused with the exit status given "
           "and one stderr line that names the option (the message contains the fragment), before "
           "anything is built or run. Generated from `tests/regression/bad_inputs.tsv` by "
           "`tests/regression/bad_inputs_table.py` (`@DATA@`: tests/data, `@FILE@`: a regular "
           "file).", "",
           "| program | message names | exit | command lines |", "|---|---|---|---|"]
    for key in order:
        prog, frag, status = key
        cmds = "; ".join(f"`{c}`" for c in groups[key])
        out.append(f"| {prog} | `{frag}` | {status} | {cmds} |")
    return "\n".join(out) + "\n"


def main():
    check = "--check" in sys.argv[1:]
    doc = open(DOC).read()
    if BEGIN not in doc or END not in doc:
        print(f"{DOC}: no {BEGIN} ... {END} markers", file=sys.stderr)
        return 1
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    new = head + BEGIN + "\n" + table() + END + tail
    if check:
        if new != doc:
            print(f"{DOC} is out of date: run {os.path.relpath(__file__)}", file=sys.stderr)
            return 1
        return 0
    with open(DOC, "w") as f:
        f.write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
