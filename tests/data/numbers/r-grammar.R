# What R makes of each row of the number table of docs/numbers.md: the value R's parser gives
# the text as an expression (how irace reads scenario files and parameter ranges) and the value
# of as.numeric() (how irace reads a target-runner's output). "not a number" where R gives an
# error, NULL, NA or something that is not numeric. Values as sprintf("%.17g"). (R's
# as.numeric() also reads "1e" and "1e+" as 1: automode refuses them, see docs/numbers.md.)
# Run: Rscript tests/data/numbers/r-grammar.R > tests/data/numbers/r-grammar.tsv
rows <- c("0.5", ".5", "1.", "-0", "01", "0x10", "1e3", "1e-04", "Inf", "-Inf", "NaN",
          "1e309", "", "+1", "0X1a", "0x1p3", "-0x10", "1E5", "1e-999", "-1e309", "00",
          "1.5e+3", "inf", "infinity", "nan", "NA", "TRUE", "FALSE", "abc", ".", "0x",
          "1,5", "e5")
show <- function(x) {
  if (is.null(x) || !is.numeric(x) || length(x) != 1 || is.na(x) && !is.nan(x)) {
    return("not a number")
  }
  sprintf("%.17g", x)
}
cat("text\tparse\tas.numeric\n")
for (s in rows) {
  parsed <- tryCatch(eval(parse(text = s)), error = function(e) NULL)
  coerced <- suppressWarnings(as.numeric(s))
  cat(s, "\t", show(parsed), "\t", show(coerced), "\n", sep = "")
}
