"""A tiny dependency-free SVG line plot for the benchmark scripts."""

import math

COLOURS = ["#1f4e9c", "#d9711c", "#2a9d4b", "#b8283a", "#6a3d9a", "#8c6d31"]


def _ticks(lo, hi, log):
    if log:
        return [10 ** e for e in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)]
    step = 10 ** math.floor(math.log10(max(hi - lo, 1e-12)))
    while (hi - lo) / step > 8:
        step *= 2
    while (hi - lo) / step < 4:
        step /= 2
    start = math.floor(lo / step) * step
    return [start + i * step for i in range(int((hi - start) / step) + 2)]


def _label(t):
    return f"{t:,.0f}" if t >= 1000 and float(t).is_integer() else f"{t:g}"


def line_plot(path, title, xlabel, ylabel, series, logx=False, logy=False):
    """Writes an SVG plot; series is a list of (name, [(x, y), ...])."""
    w, h, left, right, top, bottom = 760, 440, 80, 190, 40, 60
    xs = [x for _, pts in series for x, _ in pts]
    ys = [y for _, pts in series for _, y in pts]
    xlo, xhi = min(xs), max(xs)
    ylo, yhi = (min(ys), max(ys)) if logy else (0.0, max(ys) * 1.1 or 1.0)
    if xlo == xhi:
        xhi = xlo + 1
    if ylo == yhi:
        yhi = ylo * 10 if logy else ylo + 1

    def fx(x):
        a, b, v = (math.log10(xlo), math.log10(xhi), math.log10(x)) if logx else (xlo, xhi, x)
        return left + (v - a) / (b - a) * (w - left - right)

    def fy(y):
        a, b, v = (math.log10(ylo), math.log10(yhi), math.log10(y)) if logy else (ylo, yhi, y)
        return h - bottom - (v - a) / (b - a) * (h - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="22" text-anchor="middle" font-size="15">{title}</text>']
    for t in _ticks(xlo, xhi, logx):
        if xlo <= t <= xhi:
            out.append(f'<line x1="{fx(t):.1f}" y1="{top}" x2="{fx(t):.1f}" y2="{h - bottom}" stroke="#ddd"/>')
            out.append(f'<text x="{fx(t):.1f}" y="{h - bottom + 16}" text-anchor="middle">{_label(t)}</text>')
    for t in _ticks(ylo, yhi, logy):
        if ylo <= t <= yhi:
            out.append(f'<line x1="{left}" y1="{fy(t):.1f}" x2="{w - right}" y2="{fy(t):.1f}" stroke="#ddd"/>')
            out.append(f'<text x="{left - 6}" y="{fy(t) + 4:.1f}" text-anchor="end">{_label(t)}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{w - left - right}" height="{h - top - bottom}" fill="none" stroke="#333"/>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - 18}" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text transform="translate(18 {(top + h - bottom) / 2}) rotate(-90)" text-anchor="middle">{ylabel}</text>')
    for i, (name, pts) in enumerate(series):
        c = COLOURS[i % len(COLOURS)]
        coords = " ".join(f"{fx(x):.1f},{fy(y):.1f}" for x, y in pts)
        out.append(f'<polyline points="{coords}" fill="none" stroke="{c}" stroke-width="2"/>')
        for x, y in pts:
            out.append(f'<circle cx="{fx(x):.1f}" cy="{fy(y):.1f}" r="3" fill="{c}"/>')
        ly = top + 14 + 18 * i
        out.append(f'<line x1="{w - right + 12}" y1="{ly}" x2="{w - right + 32}" y2="{ly}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 38}" y="{ly + 4}">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
