"""Writing benchmark results: CSV for machines, markdown tables for the README."""

import csv
import os


def write_csv(path, rows, columns):
    """rows: list of dicts; columns: the keys to write, in order."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)


def markdown_table(header, rows):
    """header: column titles; rows: lists of already formatted cells."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_text(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def noisy_machine_note(rounds, warmup):
    return (f"Medians of {rounds} A/B-interleaved rounds after {warmup} warm-up round(s); "
            "[min..max] in brackets. Absolute times depend on the machine and its load; the ratios "
            "measured in one run are what to compare.")
