# Expected values for tests/race/statistics_test.cpp, computed by R itself (R 4.2, stats and
# the installed irace 3.5). Regenerate with:
#   Rscript tests/data/r-statistics.R tests/data/r-statistics.tsv
# One case per line, tab-separated: kind, name, rows, cols, data (row-major, comma-separated),
# parameters and expected values (both "key=v1,v2,...;key=..."). NA is written as NaN;
# column indices are 0-based.
suppressPackageStartupMessages(library(irace))
args <- commandArgs(trailingOnly = TRUE)
out_file <- if (length(args) >= 1) args[1] else "r-statistics.tsv"
set.seed(20240601)

num <- function(v) {
  s <- sprintf("%.17g", as.numeric(v))
  s[is.na(v)] <- "NaN"
  paste(s, collapse = ",")
}
lines <- character(0)
emit <- function(kind, name, m, params, expected) {
  m <- as.matrix(m)
  kv <- function(l) paste(names(l), vapply(l, num, ""), sep = "=", collapse = ";")
  lines <<- c(lines, paste(kind, name, nrow(m), ncol(m), num(as.vector(t(m))),
                           kv(params), kv(expected), sep = "\t"))
}

# ------------------------------------------------------------------ Friedman + Conover
# The formula of docs/race.md, Elimination, written out, checked against friedman.test and
# irace's aux2.friedman.
friedman_case <- function(name, y, alpha = 0.05) {
  n <- nrow(y); k <- ncol(y)
  r <- t(apply(y, 1L, rank))
  R <- colSums(r)
  ft <- friedman.test(y)
  ties <- sum(unlist(lapply(seq_len(n), function(i) { u <- table(r[i, ]); u^3 - u })))
  T <- 12 * sum((R - n * (k + 1) / 2)^2) / (n * k * (k + 1) - ties / (k - 1))
  p <- pchisq(T, k - 1, lower.tail = FALSE)
  if (!is.nan(T)) stopifnot(isTRUE(all.equal(unname(ft$statistic), T)),
                            isTRUE(all.equal(ft$p.value, p)))
  threshold <- NaN
  survivors <- seq_len(k)
  if (!is.nan(p) && p < alpha) {
    A <- sum(as.vector(r)^2)
    threshold <- qt(1 - alpha / 2, df = (n - 1) * (k - 1)) *
      sqrt(2 * (n * A - sum(R^2)) / ((n - 1) * (k - 1)))
    best <- which.min(R)
    survivors <- which(R - R[best] <= threshold)
  }
  irace_alive <- irace:::aux2.friedman(y, seq_len(k), rep(TRUE, k), conf.level = 1 - alpha)$alive
  stopifnot(identical(which(irace_alive), survivors))
  emit("friedman", name, y, list(alpha = alpha),
       list(statistic = if (is.nan(T)) NaN else ft$statistic, p_value = if (is.nan(T)) NaN else ft$p.value,
            rank_sums = R, best = which.min(R) - 1, threshold = threshold,
            survivors = survivors - 1))
}
effect_matrix <- function(n, k, effect, digits = NA) {
  y <- matrix(rnorm(n * k), n, k) + matrix(effect * seq_len(k), n, k, byrow = TRUE)
  if (!is.na(digits)) y <- round(y, digits)
  y
}
friedman_case("n5_k3_noise", effect_matrix(5, 3, 0))
friedman_case("n10_k4_effect", effect_matrix(10, 4, 0.8))
friedman_case("n8_k5_integer_ties", effect_matrix(8, 5, 0.5, digits = 0))
friedman_case("n20_k10_effect", effect_matrix(20, 10, 0.3))
y <- effect_matrix(6, 3, 1, digits = 0); y[2, ] <- 4; y[5, ] <- c(1, 1, 2)
friedman_case("n6_k3_tied_rows", y)
friedman_case("all_tied", matrix(3, 5, 4))
friedman_case("n15_k6_one_decimal", effect_matrix(15, 6, 0.4, digits = 1))
friedman_case("n12_k7_strong", effect_matrix(12, 7, 1.5))
friedman_case("n30_k8_weak", effect_matrix(30, 8, 0.15))
friedman_case("n5_k9_effect", effect_matrix(5, 9, 1))
friedman_case("n10_k4_alpha10", effect_matrix(10, 4, 0.3), alpha = 0.1)
friedman_case("n40_k3_ties", effect_matrix(40, 3, 0.4, digits = 0))
y <- effect_matrix(9, 5, 0.7); y[, 5] <- y[, 1]
friedman_case("n9_k5_equal_columns", y)

# ------------------------------------------------------------------ Wilcoxon (paired)
wilcox_case <- function(name, x, y, alpha = 0.05) {
  w <- suppressWarnings(wilcox.test(x, y, paired = TRUE, conf.int = TRUE))
  d <- x - y
  d <- d[d != 0]
  exact <- length(d) < 50 && length(unique(abs(d))) == length(d) && all(x != y)
  res <- cbind(x, y)
  a <- suppressWarnings(irace:::aux_friedman(res, c(TRUE, TRUE), 1:2, conf.level = 1 - alpha))
  discarded <- if (all(a$alive)) -1 else which(!a$alive) - 1
  emit("wilcox", name, res, list(alpha = alpha),
       list(statistic = w$statistic, p_value = w$p.value, n = length(d), exact = as.numeric(exact),
            pseudo_median = w$estimate, discarded = discarded, best = a$best - 1,
            by_dominance = as.numeric(all(x <= y) || all(y <= x))))
}
x <- rnorm(10); wilcox_case("n10_exact", x, x + rnorm(10, 0.5))
x <- rnorm(15); y <- x + rnorm(15, 0.7); y[3] <- x[3]; wilcox_case("n15_zero", x, y)
x <- round(rnorm(12) * 3); y <- round(rnorm(12) * 3 + 1); wilcox_case("n12_ties", x, y)
x <- rnorm(60); wilcox_case("n60_normal", x, x + rnorm(60, 0.4))
x <- rnorm(49); wilcox_case("n49_exact", x, x + rnorm(49, 0.3))
x <- rnorm(50); wilcox_case("n50_normal", x, x + rnorm(50, 0.3))
x <- rnorm(5); wilcox_case("n5_dominated", x, x + c(0.5, 1, 0.1, 2, 0.3))
x <- rnorm(5); wilcox_case("n5_mixed", x, x + c(0.5, -1, 0.1, 2, 0.3))
x <- round(rnorm(20) * 2); y <- round(rnorm(20) * 2 + 0.5); wilcox_case("n20_ties_zeros", x, y)
x <- round(rnorm(55) * 4); wilcox_case("n55_ties", x, x + round(rnorm(55, 1, 2)))
x <- rnorm(8); wilcox_case("n8_exact_mixed", x, x + rnorm(8))
x <- rnorm(3); wilcox_case("n3", x, x + c(1, -2, 0.5))
x <- rnorm(30); wilcox_case("n30_exact_strong", x + 2, x + rnorm(30, 0, 0.5))
x <- rnorm(7); wilcox_case("all_equal_rows", x, x)
x <- c(1, 2, 3, 4, 5, 6); wilcox_case("n6_constant_shift_plus_one", x, x - c(1, 1, 1, 1, 1, -1))

# psignrank for a few (q, n)
for (n in c(1, 2, 5, 10, 20, 49)) {
  q <- unique(floor(c(0, 1, n * (n + 1) / 8, n * (n + 1) / 4, n * (n + 1) / 4 + 1, n * (n + 1) / 2)))
  emit("psignrank", paste0("n", n), matrix(q, ncol = 1), list(n = n), list(p = psignrank(q, n)))
}

# ------------------------------------------------------------------ paired t-test
ttest_case <- function(name, x, y) {
  t <- t.test(x, y, paired = TRUE)
  emit("ttest", name, cbind(x, y), list(),
       list(statistic = t$statistic, df = t$parameter, p_value = t$p.value))
}
for (n in c(2, 3, 5, 10, 25, 60)) {
  x <- rnorm(n); ttest_case(paste0("n", n), x, x + rnorm(n, 0.3))
}
x <- round(rnorm(12)); ttest_case("n12_integer", x, round(x + rnorm(12, 1)))
x <- rnorm(8); ttest_case("n8_big_scale", 1e4 * x, 1e4 * x + rnorm(8, 50, 100))
x <- rnorm(20); ttest_case("n20_null", x, x + rnorm(20))
x <- rnorm(6); ttest_case("n6_strong", x, x + rnorm(6, 5, 0.1))

# ------------------------------------------------------------------ p.adjust
padjust_case <- function(name, p) {
  emit("padjust", name, matrix(p, ncol = 1), list(),
       list(none = p.adjust(p, "none"), holm = p.adjust(p, "holm"),
            bonferroni = p.adjust(p, "bonferroni")))
}
padjust_case("five", c(0.01, 0.04, 0.03, 0.005, 0.5))
padjust_case("ties", c(0.02, 0.02, 1, 0, 0.02, 0.3))
padjust_case("large", c(0.9, 0.8, 0.5, 0.45, 0.2, 0.1, 0.05, 0.01, 0.001, 0.3))
padjust_case("one", c(0.03))

# ------------------------------------------------------------------ t-test races (aux.ttest)
ttest_race_case <- function(name, y, adjust, alpha = 0.05) {
  k <- ncol(y)
  means <- colMeans(y)
  best <- which.min(means)
  pvals <- sapply(means, function(m) as.numeric(isTRUE(all.equal.numeric(means[[best]], m[[1]],
                                                                          check.attributes = FALSE))))
  for (j in which(pvals < 1)) {
    if (min(var(y[, best]), var(y[, j])) < 10 * .Machine$double.eps) next
    if (all(y[, best] <= y[, j])) next
    try(pvals[j] <- t.test(y[, best], y[, j], paired = TRUE)$p.value, silent = TRUE)
  }
  pvals <- p.adjust(pvals, method = adjust)
  a <- irace:::aux.ttest(y, rep(TRUE, k), seq_len(k), conf.level = 1 - alpha, adjust = adjust)
  stopifnot(identical(which(a$alive), which(!(pvals < alpha))), a$best == best)
  code <- c(none = 0, holm = 1, bonferroni = 2)[[adjust]]
  emit("ttest_race", name, y, list(alpha = alpha, adjust = code),
       list(best = best - 1, means = means, p_values = pvals, survivors = which(a$alive) - 1))
}
ttest_race_case("n10_k3_none", effect_matrix(10, 3, 0.6), "none")
ttest_race_case("n10_k5_holm", effect_matrix(10, 5, 0.6), "holm")
ttest_race_case("n15_k6_bonferroni", effect_matrix(15, 6, 0.5), "bonferroni")
ttest_race_case("n8_k10_holm", effect_matrix(8, 10, 0.4), "holm")
y <- effect_matrix(7, 4, 0.5); y[, 3] <- y[, 1] + 1; y[, 4] <- y[, 1]
ttest_race_case("n7_k4_dominated_and_equal", y, "none")
y <- effect_matrix(6, 3, 0.5); y[, 2] <- 2
ttest_race_case("n6_k3_constant_column", y, "holm")
ttest_race_case("n20_k4_integer_ties", effect_matrix(20, 4, 0.3, digits = 0), "bonferroni")

# ------------------------------------------------------------------ final ranking (overall.ranks)
ranks_case <- function(name, x) {
  emit("ranks", name, x, list(),
       list(friedman = irace:::overall.ranks(x, stat.test = "friedman"),
            ttest = irace:::overall.ranks(x, stat.test = "t.none")))
}
x <- effect_matrix(8, 6, 0.3); x[7:8, c(2, 5)] <- NA; x[8, 3] <- NA
ranks_case("n8_k6_three_groups", x)
x <- effect_matrix(10, 4, 0.2, digits = 0)
ranks_case("n10_k4_complete_ties", x)
x <- effect_matrix(6, 5, 0.5); x[4:6, 1] <- NA; x[5:6, 4] <- NA; x[6, 2] <- NA
ranks_case("n6_k5_staircase", x)
ranks_case("single_column", effect_matrix(5, 1, 0))

writeLines(lines, out_file)
