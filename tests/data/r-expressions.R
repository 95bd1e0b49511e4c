#!/usr/bin/env Rscript
# Expected values for tests/race/expression_test.cpp and parameters_test.cpp, computed by
# R itself (R 4.2 and irace 3.5 as installed on the project machine). Run from the repository
# root:   Rscript tests/data/r-expressions.R
# Writes:
#   tests/data/r-expressions.tsv            expression, bindings, R type, R result
#   tests/data/race/vanilla-configurations.txt   20 configurations sampled uniformly by
#                                                irace (sampleUniform) from grammar/vanilla.txt
#   tests/data/race/vanilla-command-lines.txt    irace's buildCommandLine of each of them
#   tests/data/race/vanilla-hierarchy.txt        irace's hierarchy level of each parameter
#   tests/data/race/format-command-lines.txt     same for format-configurations.txt
# String order is compared in the C locale (LC_COLLATE=C), as the C++ evaluator does.
suppressMessages(library(irace))
invisible(Sys.setlocale("LC_COLLATE", "C"))

cases <- matrix(ncol = 2, byrow = TRUE, c(
  '"1" == 1', '',
  '"1.0" == 1', '',
  '"10" > 5', '',
  '"10" < "9"', '',
  '1 == 1.0', '',
  'as.numeric("abc")', '',
  'as.numeric("  2.5 ")', '',
  'as.numeric("1e3")', '',
  'as.numeric("0x1A")', '',
  'as.numeric("Inf")', '',
  'NA & FALSE', '',
  'NA | TRUE', '',
  'NA & TRUE', '',
  'NA | FALSE', '',
  '!NA', '',
  'NA %in% c(1, 2)', '',
  'NA %in% c(1, NA)', '',
  'x %in% c(0,1,2,5)', 'x=2',
  'as.numeric(s) %in% c(0,1,2,5)', 's="3"',
  'as.numeric(s) %in% c(0,1,2,5)', 's=NA_character_',
  'as.numeric(s) == 0', 's=NA_character_',
  's == "acs"', 's="acs"',
  's != "0"', 's="0"',
  'x > 2.5 & x <= 3.5', 'x=3',
  'x > 2.5 && x <= 3.5', 'x=4',
  'x > 2.5 || y', 'x=3; y=NA',
  'FALSE && NA', '',
  'TRUE && NA', '',
  'n - 2', 'n=4',
  'n - 2', 'n=NA_real_',
  'min(n, 10)', 'n=12',
  'max(3, n)', 'n=NA_real_',
  'round(2.5)', '',
  'round(0.15, 1)', '',
  'round(-1.5)', '',
  'round(1234.5678, 2)', '',
  'round(-0.5)', '',
  'round(5.5, NaN)', '',
  'round(5.5, -0/0)', '',
  'round(1.234, Inf)', '',
  'round(1234, -Inf)', '',
  'round(-1234, -400)', '',
  'round(1.5, 1e10)', '',
  'round(1234.5678, -2.5)', '',
  'round(1234.5678, 2.5)', '',
  'round(1.5, NA)', '',
  'round(c(1.25, NA), 1)', '',
  'round(5e-324, 400)', '',
  'round(5e-324, 323)', '',
  'paste0("target-", "runner")', '',
  'paste("a", "b")', '',
  'paste("a", 1.5, TRUE, NA)', '',
  'paste("a", "b", sep = "-")', '',
  'paste0("x", c(1, 2))', '',
  'paste(c("a", "b"), collapse = "+")', '',
  'paste0("a", NULL, "b")', '',
  'file.path(".", "instances.txt")', '',
  'file.path(d, "x", c("1", "2"))', 'd="/tmp"',
  'paste0("a", file.path("b", NULL))', '',
  'floor(-2.5)', '',
  'ceiling(2.1)', '',
  'trunc(-2.7)', '',
  '7 %% 3', '',
  '-7 %% 3', '',
  '5 %% 0', '',
  '1/0', '',
  '-2^2', '',
  '2^-1', '',
  'as.character(1e6)', '',
  'as.character(100000)', '',
  'as.character(123456)', '',
  'as.character(0.0001)', '',
  'as.character(1/3)', '',
  'as.character(1.5)', '',
  'as.character(TRUE)', '',
  'as.character(0.1 + 0.2)', '',
  'TRUE == "TRUE"', '',
  '1e6 == "1e+06"', '',
  '100000 == "100000"', '',
  'is.na(NA)', '',
  'is.na(as.numeric("x"))', '',
  'is.na(s)', 's="a"',
  'c(1, "a")', '',
  'c(1, TRUE)', '',
  '1 %in% c("1", "2")', '',
  '1.0 %in% c("1.0")', '',
  'TRUE + TRUE', '',
  '!x == 1', 'x=1',
  '!(x == 1) | y == 2', 'x=1; y=2',
  'x == 1 | y == 2 & z == 3', 'x=1; y=0; z=0',
  '(x == 1 | y == 2) & z == 3', 'x=1; y=0; z=0',
  '.5 + 1e3', '',
  "'a' == \"a\"", '',
  '"b" > "a"', '',
  '"B" < "a"', '',
  'min("b", "a")', '',
  'max(1, 2, 3)', '',
  'as.numeric(TRUE)', '',
  'as.integer(2.9)', '',
  '-x', 'x=NA_real_',
  'as.numeric(S0) == 4', 'S0="4"',
  'as.numeric(NumStates) > 1', 'NumStates=1',
  'NumStates - 2', 'NumStates=4',
  'x %in% c("a", "b")', 'x=NA_character_',
  '"a" < NA', '',
  'NA == NA', '',
  '0.1 + 0.2 == 0.3', '',
  'T & F', '',
  'abs(-3)', '',
  '1e-20', '',
  '1e15', '',
  '123456789', '',
  '0.1234567890123456', '',
  'min(ants, 10)', 'ants=3',
  'p1 + 10', 'p1=0.25',
  '(alpha == 0.0) & (beta == 0.0)', 'alpha=0; beta=0',
  '(alpha == 0.0) & (beta == 0.0)', 'alpha=0; beta=NA_real_',
  'a == "x" | b > 1', 'a=NA_character_; b=2',
  'c()', '',
  '"abc" + 1', '',
  '!"a"', '',
  'sqrt(16) + exp(0) + log(1)', '',
  'max(n, 2, na.rm = TRUE)', 'n=NA_real_',
  '10 %/% 3', ''
))

show <- function(v) {
  if (is.null(v)) return("NULL")
  out <- ifelse(is.na(v) & !is.nan(v), "NA", as.character(v))
  paste(out, collapse = " ")
}
type_of <- function(v) {
  if (is.null(v)) return("logical")
  switch(typeof(v), logical = "logical", integer = "number", double = "number",
         character = "string", typeof(v))
}

rows <- character(0)
for (k in seq_len(nrow(cases))) {
  expr <- cases[k, 1]
  bindings <- cases[k, 2]
  env <- new.env(parent = baseenv())
  for (b in strsplit(bindings, ";")[[1]]) {
    if (nchar(trimws(b)) > 0) eval(parse(text = b), env)
  }
  res <- tryCatch({
    v <- suppressWarnings(eval(parse(text = expr), env))
    c(type_of(v), show(v))
  }, error = function(e) c("error", "ERROR"))
  rows <- c(rows, paste(expr, bindings, res[1], res[2], sep = "\t"))
}
writeLines(c("expression\tbindings\ttype\tresult", rows), "tests/data/r-expressions.tsv")

# Command lines built by irace itself.
command_lines <- function(params, confs) {
  sapply(seq_len(nrow(confs)), function(k) {
    buildCommandLine(confs[k, params$names, drop = FALSE], params$switches[params$names])
  })
}

params <- readParameters("grammar/vanilla.txt", digits = 4)
set.seed(42)
confs <- irace:::sampleUniform(params, 40, digits = 4)
confs <- as.data.frame(confs)[, params$names]
confs <- head(confs[!duplicated(confs), ], 20)  # a configurations file has no duplicates
write.table(confs, "tests/data/race/vanilla-configurations.txt", quote = TRUE,
            row.names = FALSE, col.names = TRUE, na = "NA")
# irace 3.5's readConfigurationsFile fails on dependent domains ("'list' object cannot be
# coerced to type 'double'" in paramLowerBound), so the tables are converted by hand here.
read_confs <- function(path, params) {
  t <- read.table(path, header = TRUE, colClasses = "character", stringsAsFactors = FALSE)
  for (p in params$names) {
    if (!(p %in% names(t))) t[[p]] <- params$domain[[p]][1]  # an omitted fixed parameter
    if (params$types[[p]] %in% c("i", "r")) t[[p]] <- as.numeric(t[[p]])
  }
  t[, params$names, drop = FALSE]
}
back <- read_confs("tests/data/race/vanilla-configurations.txt", params)
writeLines(command_lines(params, back), "tests/data/race/vanilla-command-lines.txt")
# irace's hierarchy levels of the Vanilla space, in file order.
writeLines(paste(params$names, unlist(params$hierarchy)[params$names]),
           "tests/data/race/vanilla-hierarchy.txt")

fparams <- readParameters("tests/data/race/format-parameters.txt", digits = 4)
fconfs <- read_confs("tests/data/race/format-configurations.txt", fparams)
writeLines(command_lines(fparams, fconfs), "tests/data/race/format-command-lines.txt")
