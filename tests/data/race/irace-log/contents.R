#!/usr/bin/env Rscript
# Prints what an irace log holds, one fact per line, so that tests can compare two logs or a
# log with the race's stderr (RIrace.LogOfAnInterruptedRaceHoldsItsFinishedIterations):
#   Rscript contents.R LOG.Rdata
# Lines: "iterations N" (allElites), "experimentLog N" (rows), "experiments N" (results in the
# matrix), "configurations N", "elites K: IDs" per iteration, "best ID" (getFinalElites).
suppressMessages(library(irace))
load(commandArgs(trailingOnly = TRUE)[1])
r <- iraceResults
cat("iterations", length(r$allElites), "\n")
cat("experimentLog", nrow(r$experimentLog), "\n")
cat("experiments", sum(!is.na(r$experiments)), "\n")
cat("configurations", nrow(r$allConfigurations), "\n")
for (k in seq_along(r$allElites)) cat(paste0("elites ", k, ":"), r$allElites[[k]], "\n")
cat("best", getFinalElites(r, n = 1)$.ID., "\n")
