#!/usr/bin/env python3
"""chart_check.py SVG MIN TITLE_RE...: a chart's data series are drawn.

gnuplot's SVG terminal writes each plotted series as a group
<g id="gnuplot_plot_N"> holding its title (the key's text), its line (a
path) and its points (<use> of a point symbol). For every regular
expression TITLE_RE there must be a series whose title matches it and
that draws at least MIN data points: the vertices of its lines or its
point symbols, less the key's own sample (a short line of 2 vertices and
one symbol). The same gnuplot script writes the chart's PNG, so this
checks what the PNG shows, from gnuplot's own output. Prints each series
found; exits 1 naming what is missing.
"""
import re
import sys


def series(svg):
    text = open(svg, encoding="utf-8").read()
    starts = [m.start() for m in re.finditer(r'<g id="gnuplot_plot_\d+[a-z]*"', text)]
    out = []
    for k, s in enumerate(starts):
        body = text[s:starts[k + 1] if k + 1 < len(starts) else len(text)]
        t = re.search(r"<title>([^<]*)</title>", body)
        paths = re.findall(r"<path[^>]*\sd='([^']*)'", body) + re.findall(
            r'<path[^>]*\sd="([^"]*)"', body)
        vertices = sum(len(re.findall(r"-?[\d.]+,-?[\d.]+", p)) for p in paths)
        symbols = len(re.findall(r"<use xlink:href='#gpPt", body))
        # the key's sample: a line of two vertices, and one symbol if any
        drawn = max(vertices - 2, symbols - 1, 0)
        out.append((t.group(1) if t else "", drawn))
    return out


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    svg, least, wanted = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    found = series(svg)
    for title, drawn in found:
        print(f"chart_check.py: {svg}: series '{title}': {drawn} points")
    bad = 0
    for w in wanted:
        hits = [d for t, d in found if re.search(w, t)]
        if not hits:
            print(f"chart_check.py: {svg}: no series titled /{w}/")
            bad = 1
        elif max(hits) < least:
            print(f"chart_check.py: {svg}: series /{w}/ draws {max(hits)} points, fewer than {least}")
            bad = 1
    return bad


if __name__ == "__main__":
    sys.exit(main())
