#!/usr/bin/env Rscript
# What irace 3.5 does with a time budget (maxTime), for tests/runner/race_cli_test.cpp's
# TimeBudgetsAsIrace: each row of cases.tsv ("\n" in the scenario column is a newline) is a
# scenario of its own folder, racing target-runner (every run costs 1 and takes run_time
# seconds: ties everywhere, so the counts follow from irace's arithmetic alone) on 7 instances
# with seed 1. Written to r-values.tsv, per case: the time estimation (configurations,
# instances, bound, time used, budget left), each iteration's header (experimentsUsedSoFar,
# timeUsed, boundEstimate, remainingBudget, currentBudget, nbConfigurations), the final state
# (iteration, experimentsUsedSoFar, timeUsed, remainingBudget, the stop reason) or the error.
# Run from the repository root: Rscript tests/data/race/maxtime/make.R
suppressMessages(library(irace))
here <- normalizePath("tests/data/race/maxtime")
cases <- read.delim(file.path(here, "cases.tsv"), quote = "", colClasses = "character")
out <- data.frame(case = character(), key = character(), value = character())
add <- function(case, key, value) out[nrow(out) + 1, ] <<- c(case, key, as.character(value))
field <- function(lines, key) sub(paste0("^# ", key, ": "), "", grep(paste0("^# ", key, ": "), lines, value = TRUE))
for (i in seq_len(nrow(cases))) {
  case <- cases$case[i]
  message(case)
  dir <- file.path(tempdir(), case)
  dir.create(dir, showWarnings = FALSE)
  writeLines(paste0(letters[1:7], ":", cases$run_time[i]), file.path(dir, "instances.txt"))
  writeLines(c(paste0("targetRunner = \"", file.path(here, "target-runner"), "\""),
               paste0("parameterFile = \"", file.path(here, "parameters.txt"), "\""),
               "trainInstancesFile = \"instances.txt\"", "trainInstancesDir = \"\"",
               "seed = 1", "logFile = \"irace.Rdata\"",
               strsplit(cases$scenario[i], "\\n", fixed = TRUE)[[1]]),
             file.path(dir, "scenario.txt"))
  old <- setwd(dir)
  lines <- capture.output(r <- tryCatch(irace.cmdline(paste("--scenario", file.path(dir, "scenario.txt"))),
                                        error = function(e) conditionMessage(e)))
  setwd(old)
  if (is.character(r)) {
    add(case, "error", gsub("\n", " ", sub("^== irace == ", "", r)))
    next
  }
  est <- grep("Estimated execution time is", lines, value = TRUE)
  m <- regmatches(est, regexec(paste0("is (.*) based on (.*) configurations and (.*) instances. ",
                                      "Used time: (.*), remaining time: .*, remaining budget ",
                                      "\\(experiments\\): (.*)$"), est))[[1]]
  for (k in 1:5) add(case, c("est_bound", "est_configurations", "est_instances",
                             "est_time_used", "est_remaining")[k], m[k + 1])
  starts <- grep("^# [0-9-]+ [0-9:]+ [A-Z]+: Iteration [0-9]+ of [0-9]+$", lines)
  for (j in seq_along(starts)) {
    block <- lines[starts[j]:(starts[j] + 7)]
    for (key in c("experimentsUsedSoFar", "timeUsed", "boundEstimate", "remainingBudget",
                  "currentBudget", "nbConfigurations"))
      add(case, paste0("iter", j, "_", key), field(block, key))
  }
  # The state irace saves at the start of every iteration, the last one at its stop.
  load(file.path(dir, "irace.Rdata"))
  state <- iraceResults$state
  for (key in c("indexIteration", "experimentsUsedSoFar", "timeUsed", "remainingBudget"))
    add(case, paste0("final_", key), state[[key]])
  add(case, "stop", state$completed)
  warning_line <- grep("irace will not have enough budget", lines, value = TRUE)
  add(case, "fewer_iterations_warning", length(warning_line) > 0)
}
write.table(out, file.path(here, "r-values.tsv"), sep = "\t", quote = FALSE, row.names = FALSE)
