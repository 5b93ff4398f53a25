"""A tiny dependency-free SVG line plot for the benchmark scripts."""

import math

COLOURS = ["#1f4e9c", "#d9711c", "#2a9d4b", "#b8283a", "#6a3d9a", "#8c6d31", "#17a2b8", "#777777"]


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


def line_plot(path, title, xlabel, ylabel, series, logx=False, logy=False, **extra):
    """Writes an SVG plot; series is a list of (name, [(x, y), ...]); extra: see line_plot_svg."""
    with open(path, "w") as f:
        f.write(line_plot_svg(title, xlabel, ylabel, series, logx, logy, **extra) + "\n")


def line_plot_svg(title, xlabel, ylabel, series, logx=False, logy=False, hlines=(), marks=(), ymax=None):
    """The SVG text of a line plot. hlines: (label, y) dashed reference lines;
    marks: (label, x, y) points drawn as open diamonds with their label; ymax: fixed top
    (larger values are drawn on the top edge as open circles)."""
    w, h, left, right, top, bottom = 760, 440, 80, 190, 40, 60
    xs = [x for _, pts in series for x, _ in pts] + [x for _, x, _ in marks]
    ys = [y for _, pts in series for _, y in pts] + [y for _, y in hlines] + [y for _, _, y in marks]
    xlo, xhi = min(xs), max(xs)
    ylo, yhi = (min(ys), max(ys)) if logy else (0.0, max(ys) * 1.1 or 1.0)
    if ymax is not None:
        yhi = ymax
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
        coords = " ".join(f"{fx(x):.1f},{fy(min(y, yhi)):.1f}" for x, y in pts)
        out.append(f'<polyline points="{coords}" fill="none" stroke="{c}" stroke-width="2"/>')
        for x, y in pts:
            if y > yhi:
                out.append(f'<circle cx="{fx(x):.1f}" cy="{fy(yhi):.1f}" r="5" fill="white" stroke="{c}" stroke-width="2"/>')
            else:
                out.append(f'<circle cx="{fx(x):.1f}" cy="{fy(y):.1f}" r="3" fill="{c}"/>')
        ly = top + 14 + 18 * i
        out.append(f'<line x1="{w - right + 12}" y1="{ly}" x2="{w - right + 32}" y2="{ly}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 38}" y="{ly + 4}">{name}</text>')
    for name, y in hlines:
        out.append(f'<line x1="{left}" y1="{fy(y):.1f}" x2="{w - right}" y2="{fy(y):.1f}" stroke="#b8283a" '
                   f'stroke-width="1.5" stroke-dasharray="6 4"/>')
        out.append(f'<text x="{left + 6}" y="{fy(y) + 15:.1f}" fill="#b8283a">{name}</text>')
    for name, x, y in marks:
        cx, cy = fx(x), fy(y)
        out.append(f'<path d="M{cx:.1f},{cy - 8:.1f} L{cx + 8:.1f},{cy:.1f} L{cx:.1f},{cy + 8:.1f} '
                   f'L{cx - 8:.1f},{cy:.1f} Z" fill="none" stroke="#000" stroke-width="2"/>')
        out.append(f'<text x="{cx + 10:.1f}" y="{cy + 16:.1f}">{name}</text>')
    out.append("</svg>")
    return "\n".join(out)


def bar_plot_svg(title, xlabel, bars, threshold=None, threshold_label=""):
    """The SVG text of a horizontal bar chart; bars: (label, value, group index), drawn top to bottom;
    threshold: a dashed vertical line at that value."""
    left, right, top, bottom, row = 210, 60, 52, 50, 18
    w, h = 760, top + bottom + row * len(bars)
    hi = max([v for _, v, _ in bars] + [threshold or 0]) * 1.1 or 1.0

    def fx(x):
        return left + x / hi * (w - left - right)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="22" text-anchor="middle" font-size="15">{title}</text>']
    for t in _ticks(0.0, hi, False):
        if 0 <= t <= hi:
            out.append(f'<line x1="{fx(t):.1f}" y1="{top}" x2="{fx(t):.1f}" y2="{h - bottom}" stroke="#ddd"/>')
            out.append(f'<text x="{fx(t):.1f}" y="{h - bottom + 16}" text-anchor="middle">{_label(t)}</text>')
    for i, (name, v, group) in enumerate(bars):
        y = top + i * row
        c = COLOURS[group % len(COLOURS)]
        out.append(f'<rect x="{left}" y="{y + 3}" width="{max(fx(v) - left, 0.5):.1f}" height="{row - 6}" fill="{c}"/>')
        out.append(f'<text x="{left - 6}" y="{y + row - 5}" text-anchor="end">{name}</text>')
        out.append(f'<text x="{fx(v) + 4:.1f}" y="{y + row - 5}">{v:.2f}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{w - left - right}" height="{h - top - bottom}" fill="none" stroke="#333"/>')
    if threshold is not None:
        out.append(f'<line x1="{fx(threshold):.1f}" y1="{top}" x2="{fx(threshold):.1f}" y2="{h - bottom}" '
                   f'stroke="#b8283a" stroke-width="1.5" stroke-dasharray="6 4"/>')
        out.append(f'<text x="{fx(threshold):.1f}" y="{top - 4}" text-anchor="middle" fill="#b8283a">{threshold_label}</text>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - 14}" text-anchor="middle">{xlabel}</text>')
    out.append("</svg>")
    return "\n".join(out)


def _size(svg):
    head = svg[:200]
    return (float(head.split('width="', 1)[1].split('"', 1)[0]), float(head.split('height="', 1)[1].split('"', 1)[0]))


def write_grid(path, panels, columns=1):
    """Writes SVG panels (texts from the *_svg functions) in a grid of the given columns."""
    sizes = [_size(p) for p in panels]
    cw = max(s[0] for s in sizes)
    rows = [panels[i:i + columns] for i in range(0, len(panels), columns)]
    heights = [max(_size(p)[1] for p in r) for r in rows]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{cw * columns:.0f}" height="{sum(heights):.0f}">']
    y = 0.0
    for r, rh in zip(rows, heights):
        for j, p in enumerate(r):
            out.append(p.replace("<svg ", f'<svg x="{cw * j:.0f}" y="{y:.0f}" ', 1))
        y += rh
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
