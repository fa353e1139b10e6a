/* The studies' charts: a gnuplot script per CSV, drawn as PNG and SVG. */
#ifndef ANET_STUDY_CHARTS_H
#define ANET_STUDY_CHARTS_H

#include <stdio.h>

#include "core/error.h"

/* Writes chart `chart` of a script: its settings and its plot command
 * (the terminal, output and data file separator are set). */
typedef void (*anet_study_chart_fn)(FILE *f, int chart, const void *ctx);

/* gnuplot draws the charts names[0..n-1] of DIR/BASE.csv as PNG and SVG
 * (DIR/<name>.png, .svg, through temporary names renamed into place),
 * from the script DIR/BASE.gp, which is kept. gnuplot runs in DIR without
 * a shell, so the script's paths are relative and any folder name works.
 * ANET_OK, or ANET_EIO with err set if the script cannot be written or
 * gnuplot cannot be started, fails (naming its log, DIR/.gnuplot.log) or
 * is stopped by a signal. */
int anet_study_charts(const char *dir, const char *base, const char *const *names, int n,
                      anet_study_chart_fn body, const void *ctx, anet_error *err);

#endif
