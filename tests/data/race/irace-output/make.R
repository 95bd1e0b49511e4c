#!/usr/bin/env Rscript
# R irace 3.5's standard output, for tests/runner/race_cli_test.cpp's IraceOutputAsR: each row of
# cases.tsv ("\n" in the scenario column is a newline) is a scenario of its own folder racing
# target-runner (its costs and times depend on the configuration ID and the instance only, so R's
# random numbers change no row of the race table) over tests/data/race/capping/parameters.txt on
# instances 1..20 in file order, deterministic, seed 1. Written per case: r-stdout/CASE.txt,
# irace.cmdline()'s whole standard output without the banner (the lines up to "# called with:"),
# the case's folder written EXECDIR.
# Run from the repository root: Rscript tests/data/race/irace-output/make.R
suppressMessages(library(irace))
here <- normalizePath("tests/data/race/irace-output")
cases <- read.delim(file.path(here, "cases.tsv"), quote = "", colClasses = "character")
dir.create(file.path(here, "r-stdout"), showWarnings = FALSE)
for (i in seq_len(nrow(cases))) {
  case <- cases$case[i]
  message(case)
  dir <- file.path(tempdir(), case)
  dir.create(dir, showWarnings = FALSE)
  writeLines(as.character(1:20), file.path(dir, "instances.txt"))
  file.copy(file.path(here, "configurations.txt"), dir, overwrite = TRUE)
  writeLines(c(paste0("targetRunner = \"", file.path(here, "target-runner"), "\""),
               paste0("parameterFile = \"", file.path(normalizePath("tests/data/race/capping"), "parameters.txt"), "\""),
               "trainInstancesFile = \"instances.txt\"", "trainInstancesDir = \"\"",
               paste0("execDir = \"", dir, "\""), "seed = 1", "logFile = \"\"",
               "maxExperiments = 300", "deterministic = 1", "sampleInstances = 0",
               "softRestart = 0",
               strsplit(cases$scenario[i], "\\n", fixed = TRUE)[[1]]),
             file.path(dir, "scenario.txt"))
  old <- setwd(dir)
  lines <- capture.output(irace.cmdline(paste("--scenario", file.path(dir, "scenario.txt"))))
  setwd(old)
  lines <- lines[-seq_len(grep("^# called with:", lines)[1])]
  writeLines(gsub(dir, "EXECDIR", lines, fixed = TRUE), file.path(here, "r-stdout",
                                                                   paste0(case, ".txt")))
}
