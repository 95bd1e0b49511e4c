#!/usr/bin/env Rscript
# R's own serialization of the values race/r_data's tests build (tests/race/r_data_test.cpp,
# RData.SerializesAsR): serialize(x, NULL, xdr = TRUE, version = 2) in hexadecimal, one case per
# line of serialized.tsv. Run from the repository root with R 4.2 (Debian 12):
#   Rscript tests/data/race/rdata/make.R
cases <- list(
  named_list = list(a = 1L, b = "x", c = c(1.5, NA), d = NA, e = NULL),
  data_frame = data.frame(x = c(1, 2), s = c("a", "b")),
  call = quote(a == "x" & b %in% c("u", "v")),
  named_arguments = quote(f(x = 1, 2)),
  matrix = matrix(c(1, NA, 3, 4), 2, 2, dimnames = list(c("1", "2"), c("a", "b"))),
  logicals = c(TRUE, FALSE, NA),
  strings = c("\u00e9t\u00e9", NA, ""),
  integers = c(-1L, NA, 2147483647L),
  special_reals = c(Inf, -Inf, NaN, 0.1 + 0.2, -0),
  null = NULL)
hex <- vapply(cases, function(x) paste(as.character(serialize(x, NULL, xdr = TRUE, version = 2)),
                                       collapse = ""), "")
write.table(data.frame(case = names(cases), hex = hex), "tests/data/race/rdata/serialized.tsv",
            sep = "\t", quote = FALSE, row.names = FALSE)
# The calls R's parse() makes of condition and forbidden texts (race::Expression::to_r), one
# per line of expressions.tsv: the text, then serialize(parse(text = ., keep.source = FALSE)[[1]]).
texts <- c('algo %in% c("fast", "slow")', '(alpha == 0) & (beta == 0)', 'as.numeric(S0) == 0',
           'x > -1 && !is.na(y)', 'T | F', 'n >= 2L', 'round(x, digits = 2) < Inf',
           'NumStates-2', 'a^2 %% 3 != NA', 'NA_character_ == z', 'TRUE', '"s" == \'t\'')
hex <- vapply(texts, function(t) paste(as.character(serialize(parse(text = t, keep.source = FALSE)[[1]],
                                                              NULL, xdr = TRUE, version = 2)),
                                       collapse = ""), "")
write.table(data.frame(text = texts, hex = hex), "tests/data/race/rdata/expressions.tsv",
            sep = "\t", quote = FALSE, row.names = FALSE)
