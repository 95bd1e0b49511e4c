#!/usr/bin/env Rscript
# What irace 3.5 does under capping, for tests/runner/race_cli_test.cpp's CappingAsIrace: each
# row of cases.tsv ("\n" in the scenario column is a newline) is a scenario of its own folder,
# racing target-runner (its run times depend on the configuration ID and the instance only, so
# R's random numbers do not matter) on instances 1..20 in file order, deterministic, with
# maxExperiments = 300 over 3 iterations. Written per case: r-calls/CASE.txt, every call of the
# target-runner in order ("ID IID BOUND", BOUND as irace passes it), and to r-values.tsv the
# number of experiments, the best configuration, each iteration's elites, the race table's
# markers and its concordance columns.
# Run from the repository root: Rscript tests/data/race/capping/make.R
suppressMessages(library(irace))
here <- normalizePath("tests/data/race/capping")
cases <- read.delim(file.path(here, "cases.tsv"), quote = "", colClasses = "character")
dir.create(file.path(here, "r-calls"), showWarnings = FALSE)
out <- data.frame(case = character(), key = character(), value = character())
add <- function(case, key, value) out[nrow(out) + 1, ] <<- c(case, key, as.character(value))
for (i in seq_len(nrow(cases))) {
  case <- cases$case[i]
  message(case)
  dir <- file.path(tempdir(), case)
  dir.create(dir, showWarnings = FALSE)
  writeLines(as.character(1:20), file.path(dir, "instances.txt"))
  writeLines(c(paste0("targetRunner = \"", file.path(here, "target-runner"), "\""),
               paste0("parameterFile = \"", file.path(here, "parameters.txt"), "\""),
               "trainInstancesFile = \"instances.txt\"", "trainInstancesDir = \"\"",
               paste0("execDir = \"", dir, "\""), "seed = 1", "logFile = \"irace.Rdata\"",
               "maxExperiments = 300", "nbIterations = 3", "deterministic = 1",
               "sampleInstances = 0", "softRestart = 0", "capping = 1",
               strsplit(cases$scenario[i], "\\n", fixed = TRUE)[[1]]),
             file.path(dir, "scenario.txt"))
  unlink(file.path(dir, "calls.txt"))
  old <- setwd(dir)
  lines <- capture.output(irace.cmdline(paste("--scenario", file.path(dir, "scenario.txt"))))
  setwd(old)
  file.copy(file.path(dir, "calls.txt"), file.path(here, "r-calls", paste0(case, ".txt")),
            overwrite = TRUE)
  load(file.path(dir, "irace.Rdata"))
  add(case, "experiments", iraceResults$state$experimentsUsedSoFar)
  elites <- iraceResults$allElites
  for (j in seq_along(elites)) add(case, paste0("elites", j), paste(elites[[j]], collapse = " "))
  # The race table's markers, one string per race ("|c|  12|..." lines: the first column).
  markers <- sub("^\\|(.)\\|.*$", "\\1", grep("^\\|.\\|", lines, value = TRUE))
  add(case, "markers", paste(markers, collapse = ""))
  # Each row's last three columns (Spearman's rho, Kendall's W, Qvar), rows separated by ";".
  rows <- grep("^\\|.\\|", lines, value = TRUE)
  add(case, "concordance", paste(sub("^.*\\|([^|]*\\|[^|]*\\|[^|]*)\\|$", "\\1", rows),
                                 collapse = ";"))
}
write.table(out, file.path(here, "r-values.tsv"), sep = "\t", quote = FALSE, row.names = FALSE)
