#pragma once
// papers/snakeboard.md: the stochastic snakeboard's mean to T = 10 (past the
// paper), rendered from mechanics::snakeboard_mean_study runs made in the
// same `nhdiff report` invocation.
#include <string>
#include <vector>

#include "nhdiff/mechanics/snakeboard_study.hpp"

namespace nhdiff::verify {

/// The studies to run for the report (σ = 0.1 and 0.3, the paper's start,
/// built-in parameters, T = 10); `quick` shrinks path counts for tests.
std::vector<mechanics::SnakeboardMeanStudy> run_snakeboard_studies(bool quick, std::uint64_t seed,
                                                                   int threads = 0);
/// The same, computed once per (quick, seed) and kept for the process (the
/// figure and papers/snakeboard.md show the same runs).
const std::vector<mechanics::SnakeboardMeanStudy>& snakeboard_studies(bool quick,
                                                                      std::uint64_t seed,
                                                                      int threads = 0);

/// Markdown for papers/snakeboard.md.
std::string render_snakeboard_study(const std::vector<mechanics::SnakeboardMeanStudy>& studies);

}  // namespace nhdiff::verify
