#!/usr/bin/env Rscript
# Compares `automode ablation` with R irace 3.5's ablation() on the same irace log
# (RIrace.AblationAsIrace, docs/ablation.md):
#   Rscript compare.R LOG.Rdata OURS-ABLATION.Rdata
# R's ablation() runs from configuration 1 to the last iteration's best, type "full", on the
# log's deterministic toy target; then the two ablation logs must have the same trajectory, the
# same changes per step and the same mean cost per trajectory configuration (the pairs' order
# differs: R draws it with its own random numbers), and R's plotAblation() must draw ours.
# Prints one "ok ..." line per check; stops on the first failure.
suppressMessages(library(irace))
args <- commandArgs(trailingOnly = TRUE)
check <- function(ok, what) {
  if (!isTRUE(ok)) stop("check failed: ", what)
  cat("ok", what, "\n")
}
r <- ablation(args[1], ablationLogFile = NULL)
load(args[2])
ours <- ablog
check(identical(as.numeric(unname(ours$trajectory)), as.numeric(unname(r$trajectory))),
      paste("trajectory", paste(r$trajectory, collapse = " ")))
check(identical(names(ours$trajectory)[1], "source"), "the trajectory's names")
check(identical(ours$changes, r$changes), "changes per step")
means <- function(a) colMeans(a$experiments[, as.character(a$trajectory), drop = FALSE])
check(isTRUE(all.equal(unname(means(ours)), unname(means(r)))), "mean cost along the trajectory")
check(identical(ours$best$.ID., r$best$.ID.), paste("best", r$best$.ID.))
check(ours$complete, "complete")
pdf_file <- tempfile(fileext = ".pdf")
plotAblation(ours, pdf.file = pdf_file)
check(file.exists(pdf_file) && file.size(pdf_file) > 1000, "plotAblation() draws ours")
