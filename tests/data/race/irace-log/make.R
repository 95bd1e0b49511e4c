#!/usr/bin/env Rscript
# The irace.Rdata R irace 3.5 writes (kept as r-irace.Rdata) for this toy (scenario.txt: a deterministic cost of the
# five parameters of parameters.txt on five instances, 200 experiments, seed 3), kept as the
# reference our --log-file is compared with (check.R, RIrace.LogFileIsReadByIracesFunctions).
# Run from the repository root: Rscript tests/data/race/irace-log/make.R
suppressMessages(library(irace))
here <- normalizePath("tests/data/race/irace-log")
dir <- file.path(tempdir(), "irace-log")
dir.create(dir, showWarnings = FALSE)
invisible(file.copy(file.path(here, c("scenario.txt", "parameters.txt", "instances.txt", "target-runner")),
          dir, overwrite = TRUE))
Sys.chmod(file.path(dir, "target-runner"), "755")
old <- setwd(dir)
invisible(capture.output(irace.cmdline("--scenario scenario.txt --log-file irace.Rdata")))
setwd(old)
invisible(file.copy(file.path(dir, "irace.Rdata"), file.path(here, "r-irace.Rdata"), overwrite = TRUE))
