# The design-mean view of assess-k3.csv (3 assessment runs per design and model, scores in
# steps of 0.05 with many ties), computed directly with R's wilcox.test, independently of
# scripts/analyze-paper; tests/runner/paper_assess_test.cpp compares the two
# (docs/paper-protocol.md, Two views). Regenerate with:
#   Rscript tests/data/paper/assess-k3-expected.R > tests/data/paper/assess-k3-expected.csv
# Rows: kind "mean" (a design's mean over its runs on a model), "gap" (design means,
# simulation minus a pseudo-reality or their mean "pooled": Hodges-Lehmann estimate, 95 %
# interval as R achieves it, its level, two-sided p), "versus" (AutoMoDe-Vanilla against
# EvoStick on a model: two-sided rank-sum p).
here <- dirname(sub("^--file=", "", grep("^--file=", commandArgs(FALSE), value = TRUE)[1]))
x <- read.csv(file.path(here, "assess-k3.csv"), stringsAsFactors = FALSE)
num <- function(v) if (is.na(v)) "NA" else sprintf("%.17g", v)
out <- "kind,method,model,design,estimate,ci_low,ci_high,ci_level,p_value"
models <- c("reference", "pr1-noise", "pr2-distortions")
means <- list()
for (method in c("vanilla", "evostick")) {
  m <- matrix(NA, nrow = 6, ncol = 3, dimnames = list(NULL, models))
  for (design in 1:6) for (model in models) {
    s <- x$score[x$method == method & x$design == design & x$model == model]
    stopifnot(length(s) == 3)
    # R's mean(), as a design-mean view takes it: sum(s) / 3 differs in the last bit for some
    # designs, which breaks or makes ties of the paired differences and so changes R's method.
    m[design, model] <- mean(s)
    out <- c(out, sprintf("mean,%s,%s,%d,%s,NA,NA,NA,NA", method, model, design, num(m[design, model])))
  }
  means[[method]] <- m
  for (model in c("pr1-noise", "pr2-distortions", "pooled")) {
    real <- if (model == "pooled") apply(m[, c("pr1-noise", "pr2-distortions")], 1, mean) else m[, model]
    t <- suppressWarnings(wilcox.test(m[, "reference"], real, paired = TRUE, conf.int = TRUE, conf.level = 0.95))
    out <- c(out, sprintf("gap,%s,%s,NA,%s,%s,%s,%s,%s", method, model, num(unname(t$estimate)),
                          num(t$conf.int[1]), num(t$conf.int[2]), num(attr(t$conf.int, "conf.level")), num(t$p.value)))
  }
}
for (model in c(models, "pooled")) {
  pick <- function(m) if (model == "pooled") apply(m[, c("pr1-noise", "pr2-distortions")], 1, mean) else m[, model]
  t <- suppressWarnings(wilcox.test(pick(means$vanilla), pick(means$evostick)))
  out <- c(out, sprintf("versus,vanilla,%s,NA,NA,NA,NA,NA,%s", model, num(t$p.value)))
}
writeLines(out)
