#!/usr/bin/env Rscript
# What R reads in the irace log R irace 3.5 wrote (tests/data/race/irace-log/r-irace.Rdata), one
# line per value of iraceResults, walked depth first: its path ($name, or [[k]] where unnamed),
# typeof(), length() and its first three elements (doubles as %.17g). race/r_data's reader must
# find the same (RData.ReadsTheLogRIraceWrote). Run from the repository root:
#   Rscript tests/data/race/rdata/facts.R
load("tests/data/race/irace-log/r-irace.Rdata")
rows <- character()
walk <- function(x, path) {
  type <- typeof(x)
  shown <- ""
  if (is.atomic(x) && length(x) > 0) {
    head <- x[seq_len(min(3, length(x)))]
    shown <- paste(if (is.double(head)) ifelse(is.na(head) & !is.nan(head), "NA", sprintf("%.17g", head))
                   else ifelse(is.na(head), "NA", as.character(head)), collapse = ",")
  }
  rows <<- c(rows, paste(path, type, length(x), shown, sep = "\t"))
  if (type %in% c("list", "expression")) {
    n <- names(x)
    for (k in seq_along(x)) {
      step <- if (!is.null(n) && !is.na(n[k]) && n[k] != "") paste0("$", n[k]) else paste0("[[", k, "]]")
      walk(x[[k]], paste0(path, step))
    }
  }
}
walk(iraceResults, "iraceResults")
writeLines(c("path\ttype\tlength\tfirst", rows), "tests/data/race/rdata/r-irace-facts.tsv")
