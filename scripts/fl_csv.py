"""Shared helper of the plot scripts: read a CSV written by common/io.hpp's CsvWriter.

The header names each column with its unit, `name [unit]`; columns are returned by name."""
import csv


def read_columns(path):
    """{name: [float, ...]} for every column of the file (units stripped from the names)."""
    with open(path) as f:
        r = csv.reader(f)
        header = [h.split(" [")[0] for h in next(r)]
        cols = {h: [] for h in header}
        for row in r:
            for h, v in zip(header, row):
                cols[h].append(float(v))
    return cols
