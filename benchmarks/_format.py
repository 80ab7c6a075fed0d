"""Formatting shared by the benchmark scripts."""


def fmt_time(x):
    """A duration in seconds with a unit that keeps three significant digits readable ('-' for None)."""
    if x is None:
        return "-"
    if x >= 100:
        return f"{x:.0f} s"
    if x >= 1:
        return f"{x:.2f} s"
    if x >= 1e-3:
        return f"{x * 1e3:.1f} ms"
    return f"{x * 1e6:.0f} us"
