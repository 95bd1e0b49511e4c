#!/usr/bin/env Rscript
# Values of irace 3.5's readScenario() for tests/race/scenario_test.cpp's R-constructs table:
# each row of cases.tsv ("\n" in the scenario column is a newline) is written to a
# scenario.txt of its own folder and read by irace; its option's value is written to
# r-values.tsv, with that folder's path as DIR and "NULL" for an option the file leaves unset.
# Run from the repository root: Rscript tests/data/race/scenario-r/make.R
suppressMessages(library(irace))
here <- "tests/data/race/scenario-r"
cases <- read.delim(file.path(here, "cases.tsv"), quote = "", colClasses = "character")
out <- data.frame(case = character(), option = character(), value = character())
for (i in seq_len(nrow(cases))) {
  dir <- file.path(tempdir(), cases$case[i])
  dir.create(dir, showWarnings = FALSE)
  file <- file.path(dir, "scenario.txt")
  writeLines(gsub("\\n", "\n", cases$scenario[i], fixed = TRUE), file)
  s <- readScenario(file)
  v <- s[[cases$option[i]]]
  value <- if (is.null(v)) "NULL" else gsub(normalizePath(dir), "DIR", as.character(v), fixed = TRUE)
  out[nrow(out) + 1, ] <- c(cases$case[i], cases$option[i], value)
}
write.table(out, file.path(here, "r-values.tsv"), sep = "\t", quote = FALSE, row.names = FALSE)
