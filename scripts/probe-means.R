# Averages per-step probe files (runner/probes.hpp columns; one file per seed) into 10-step
# windows: for each window, the mean over seeds of each column (NA values left out) and,
# for the stopped robots' speed, the number of seeds that had stopped robots.
#   Rscript scripts/probe-means.R OUT.csv FILE...
args <- commandArgs(trailingOnly = TRUE)
if (length(args) < 2) stop("usage: Rscript scripts/probe-means.R OUT.csv FILE...")
out <- args[1]
runs <- lapply(args[-1], function(f) read.csv(f, na.strings = "NA"))
all <- do.call(rbind, runs)
all$window <- (all$step - 1) %/% 10
cols <- setdiff(names(all), c("seed", "step", "window"))
windows <- split(all[cols], all$window)
means <- do.call(rbind, lapply(windows, function(w) colMeans(w, na.rm = TRUE)))
means <- data.frame(window = as.integer(names(windows)), means)
means$step <- means$window * 10 + 10
means$seeds <- length(runs)
means$window <- NULL
means <- means[c("step", "seeds", cols)]
tmp <- paste0(out, ".tmp")
means[] <- lapply(means, signif, 6)
write.csv(means, tmp, row.names = FALSE, quote = FALSE)
invisible(file.rename(tmp, out))
cat(sprintf("probe-means: %d runs -> %s\n", length(runs), out), file = stderr())
