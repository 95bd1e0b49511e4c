# Draws the probe time series of two or more sides (scripts/fidelity-probes output, 10-step
# window means) over each other, one panel per probe, into one PNG.
#   Rscript scripts/plot-probes.R OUT.png TITLE LABEL=MEANS.csv [LABEL=MEANS.csv ...]
args <- commandArgs(trailingOnly = TRUE)
if (length(args) < 3) stop("usage: Rscript scripts/plot-probes.R OUT.png TITLE LABEL=MEANS.csv ...")
out <- args[1]
title <- args[2]
sides <- strsplit(args[-(1:2)], "=", fixed = TRUE)
labels <- vapply(sides, `[`, "", 1)
data <- lapply(sides, function(s) read.csv(s[2]))
panels <- list(
  list("state0", "robots in state 0"), list("state1", "robots in state 1"),
  list("on_spot", "robots on a spot (both)"), list("stopped_speed", "speed of stopped robots (m/s)"),
  list("msgs_mean", "RAB messages received per robot"), list("attr_len", "attraction vector length (1/(1+r))"),
  list("attr_bearing_abs", "|bearing| of the attraction vector (rad)"), list("contacts", "touching pairs"))
colours <- c("black", "#d95f02", "#1b9e77", "#7570b3")
png(out, width = 1400, height = 1400, res = 120)
par(mfrow = c(4, 2), mar = c(4, 4.5, 2, 1), oma = c(0, 0, 2.5, 0))
for (p in panels) {
  column <- p[[1]]
  series <- lapply(data, function(d) {
    if (column == "on_spot") d$on_spot_pos + d$on_spot_neg else d[[column]]
  })
  values <- unlist(series)
  values <- values[is.finite(values)]
  range_y <- if (length(values) > 0) range(values) else c(0, 1)  # a PFSM without stop states
  plot(NULL, xlim = c(0, max(data[[1]]$step)), ylim = range_y, xlab = "control step",
       ylab = "", main = p[[2]])
  for (k in seq_along(data)) lines(data[[k]]$step, series[[k]], col = colours[k], lwd = 1.5)
  legend("topleft", legend = sprintf("%s (%d seeds)", labels, vapply(data, function(d) d$seeds[1], 0)),
         col = colours[seq_along(data)], lwd = 1.5, bty = "n", cex = 0.8)
}
mtext(title, outer = TRUE, cex = 1.2)
invisible(dev.off())
cat(sprintf("plot-probes: %s\n", out), file = stderr())
