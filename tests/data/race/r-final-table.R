#!/usr/bin/env Rscript
# Expected output of irace's final "# Best configurations" table for tests/race/r_print_test.cpp,
# printed by irace 3.5 itself (configurations.print, as irace_common() calls it: print of the
# data frame with digits = 15, columns in irace's hierarchy order, width 80). Run from the
# repository root:   Rscript tests/data/race/r-final-table.R
# Writes:
#   tests/data/race/format-table.txt    the rows of format-configurations.txt, IDs 3 12 100 7,
#                                       one row with 'a' set to NA
#   tests/data/race/vanilla-table.txt   the first 6 rows of vanilla-configurations.txt,
#                                       IDs 17 3 120 45 8 1000 (wraps at 80 columns)
suppressMessages(library(irace))
options(width = 80)

# irace 3.5's readConfigurationsFile fails on dependent domains, so the tables are read by
# hand (as tests/data/r-expressions.R does) and put in irace's column order.
read_confs <- function(path, params) {
  t <- read.table(path, header = TRUE, colClasses = "character", stringsAsFactors = FALSE)
  for (p in params$names) {
    if (!(p %in% names(t))) t[[p]] <- params$domain[[p]][1]  # an omitted fixed parameter
    if (params$types[[p]] %in% c("i", "r")) t[[p]] <- as.numeric(t[[p]])
  }
  t[, names(params$conditions), drop = FALSE]
}
table_of <- function(confs, ids) {
  confs <- cbind(.ID. = ids, confs, .PARENT. = NA)
  capture.output(irace:::configurations.print(confs))
}

fparams <- readParameters("tests/data/race/format-parameters.txt", digits = 4)
fconfs <- read_confs("tests/data/race/format-configurations.txt", fparams)
fconfs$a[3] <- NA
writeLines(table_of(fconfs, c(3, 12, 100, 7)), "tests/data/race/format-table.txt")

vparams <- readParameters("grammar/vanilla.txt", digits = 4)
vconfs <- head(read_confs("tests/data/race/vanilla-configurations.txt", vparams), 6)
writeLines(table_of(vconfs, c(17, 3, 120, 45, 8, 1000)), "tests/data/race/vanilla-table.txt")
