#!/usr/bin/env Rscript
# Checks an irace log written by `automode race --log-file` (RIrace.LogFileIsReadByIracesFunctions):
#   Rscript check.R OURS.Rdata BEST_ID
# against r-irace.Rdata, the log R irace 3.5 wrote for the same scenario (make.R): the same
# fields with the same types (parameters identical, as R reads the parameter file), and
# irace's own functions work on ours: getFinalElites() gives our best, getConfigurationById()
# finds configurations, ablation() runs. Prints one "ok ..." line per check; stops on the first
# failure.
suppressMessages(library(irace))
args <- commandArgs(trailingOnly = TRUE)
ours_file <- args[1]
best <- as.numeric(args[2])
here <- dirname(normalizePath(sub("^--file=", "", grep("^--file=", commandArgs(), value = TRUE))))
load(file.path(here, "r-irace.Rdata"))
r <- iraceResults
load(ours_file)
ours <- iraceResults
check <- function(ok, what) {
  if (!isTRUE(ok)) stop("check failed: ", what)
  cat("ok", what, "\n")
}
check(identical(sort(names(ours)), sort(names(r))), "the iraceResults fields")
for (f in names(r$parameters))
  check(identical(ours$parameters[[f]], r$parameters[[f]]), paste("parameters$", f, sep = ""))
check(identical(sort(names(ours$scenario)), sort(names(r$scenario))), "the scenario's names")
for (f in names(r$scenario))
  check(identical(class(ours$scenario[[f]]), class(r$scenario[[f]])), paste("scenario$", f, "'s class", sep = ""))
same <- setdiff(names(r$scenario), c("scenarioFile", "parameterFile", "logFile", "trainInstancesFile",
                                     "targetRunner", "execDir", "instances", "seed"))
for (f in same)
  check(identical(ours$scenario[[f]], r$scenario[[f]]), paste("scenario$", f, sep = ""))
check(identical(basename(ours$scenario$instances), basename(r$scenario$instances)), "scenario$instances")
check(identical(sapply(ours$allConfigurations, class), sapply(r$allConfigurations, class)),
      "allConfigurations' columns")
check(identical(dimnames(ours$experimentLog)[[2]], dimnames(r$experimentLog)[[2]]), "experimentLog's columns")
check(is.matrix(ours$experiments) && ncol(ours$experiments) == nrow(ours$allConfigurations),
      "experiments: one column per configuration")
check(all(ours$experimentLog[, "configuration"] %in% ours$allConfigurations$.ID.), "experimentLog's IDs")
check(getFinalElites(ours, n = 1)$.ID. == best, "getFinalElites(n = 1) is our best")
check(nrow(getConfigurationById(ours, ids = c(1, best))) == 2, "getConfigurationById")
setwd(dirname(ours_file))
ab <- suppressWarnings(ablation(iraceResults = ours_file, ablationLogFile = NULL))
check(ab$complete && length(ab$trajectory) >= 2, "ablation() from configuration 1 to the best")
