#!/usr/bin/env Rscript
# Kendall's W, Spearman's rho and the Qvar of irace 3.5's race table (irace's concordance() and
# dataVariance(), R/utils.R) for fixed cost matrices, one per line of values.tsv, for
# race::concordance and race::data_variance (tests/race/statistics_test.cpp). Run from the
# repository root with R irace 3.5 installed:
#   Rscript tests/data/race/concordance/make.R
library(irace)
concordance <- getFromNamespace("concordance", "irace")
data_variance <- getFromNamespace("dataVariance", "irace")
cases <- list(
  agree = matrix(c(1, 2, 3, 4,  2, 3, 4, 5,  0.5, 0.7, 0.9, 1.1), nrow = 3, byrow = TRUE),
  disagree = matrix(c(1, 2, 3,  3, 2, 1,  2, 1, 3,  1, 3, 2), nrow = 4, byrow = TRUE),
  ties = matrix(c(1, 1, 2, 5,  4, 4, 4, 1,  2, 3, 3, 3,  7, 6, 7, 5), nrow = 4, byrow = TRUE),
  all_tied = matrix(c(1, 1, 1,  2, 2, 2), nrow = 2, byrow = TRUE),
  some_rows_tied = matrix(c(1, 1, 1,  3, 1, 2,  0.25, 0.5, 0.125), nrow = 3, byrow = TRUE),
  two_by_two = matrix(c(10.5, 3.25,  8, 9), nrow = 2, byrow = TRUE),
  wide = matrix(c(5.1, 4.9, 7.3, 1.2, 8.8, 6.4, 3.3,  2.2, 9.1, 4.4, 4.4, 0.1, 7.7, 5.5),
                nrow = 2, byrow = TRUE))
f <- function(x) sprintf("%.17g", x)
rows <- vapply(names(cases), function(name) {
  m <- cases[[name]]
  conc <- concordance(m)
  paste(name, nrow(m), ncol(m), paste(f(as.vector(t(m))), collapse = ","),
        f(conc$kendall.w), f(conc$spearman.rho), f(data_variance(m)),
        sprintf("|%+4.2f|%.2f|%.4f|", conc$spearman.rho, conc$kendall.w, data_variance(m)),
        sep = "\t")
}, "")
writeLines(c("case\trows\tcols\tvalues\tkendall_w\tspearman_rho\tqvar\tprinted", rows),
           "tests/data/race/concordance/values.tsv")
